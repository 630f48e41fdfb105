"""CI's bounded mutant stage (``tools/mutants.py --since-record``): which mutants the record of the
last complete run vouches for, the sample drawn from the commit's hash, and the recorded killers
run first (``tools/mutant_pytest_plugin.py``)."""

from __future__ import annotations

import copy
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import mutants as mt  # noqa: E402


def _clean_record() -> dict:
    """A record that vouches for every mutant as the checkout is now."""
    rec = {"commit": "0" * 40, "date": "2026-12-22 00:00 UTC", "mutants": {}}
    for m in mt.MUTANTS:
        rec["mutants"][m.name] = {
            "file": str(mt._target(m)), "file_sha256": mt._sha256(ROOT / mt._target(m)), "verdict": "killed",
            "seconds": 30.0, "killers": ["test_energy::test_x"],
            "killer_modules": {"tests/test_energy.py": mt._sha256(ROOT / "tests/test_energy.py")}}
    return rec


def test_a_record_that_vouches_for_everything_leaves_only_the_sample():
    chosen, why = mt.since_record(list(mt.MUTANTS), _clean_record(), 5, "abc")
    assert len(chosen) == 5 and all(w.startswith("sampled") for w in why.values())


def test_what_the_record_cannot_vouch_for_always_runs():
    rec = _clean_record()
    names = [m.name for m in mt.MUTANTS]
    del rec["mutants"][names[0]]
    rec["mutants"][names[1]]["file_sha256"] = "changed"
    rec["mutants"][names[2]]["verdict"] = "WEAK"
    rec["mutants"][names[3]]["killer_modules"] = {"tests/test_energy.py": "changed"}
    chosen, why = mt.since_record(list(mt.MUTANTS), rec, 0, "abc")
    assert [m.name for m in chosen] == names[:4]
    assert why[names[0]] == "new since the complete run"
    assert why[names[1]] == f"{mt._target(mt.MUTANTS[1])} changed"
    assert why[names[2]] == "WEAK in the complete run"
    assert "tests/test_energy.py changed" in why[names[3]]
    # no record at all: every mutant
    chosen, _ = mt.since_record(list(mt.MUTANTS), None, 0, "abc")
    assert len(chosen) == len(mt.MUTANTS)


def test_the_sample_is_the_commits_and_successive_commits_draw_every_mutant():
    rec = _clean_record()
    a, _ = mt.since_record(list(mt.MUTANTS), copy.deepcopy(rec), 8, "1" * 40)
    b, _ = mt.since_record(list(mt.MUTANTS), copy.deepcopy(rec), 8, "1" * 40)
    assert a == b  # the same commit draws the same sample
    drawn: set[str] = set()
    for k in range(100):  # a hundred commits of 8 draws: each mutant missed with probability (1 - 8/55)^100 = 1.5e-7
        chosen, _ = mt.since_record(list(mt.MUTANTS), rec, 8, f"{k:040x}")
        drawn.update(m.name for m in chosen)
    assert drawn == {m.name for m in mt.MUTANTS}


def test_the_committed_record_is_a_complete_run_that_killed_every_mutant():
    """The record CI reads: every mutant of the list, each killed by an assertion of a test module
    that the mutation tool may run (no stored-output comparison)."""
    rec = mt.read_record()
    assert rec is not None, f"no record in {mt.RECORD}: run make mutants"
    assert rec["all_killed"] and set(rec["mutants"]) == {m.name for m in mt.MUTANTS}
    allowed = {Path(m).stem for m in mt.TEST_MODULES}
    for name, r in rec["mutants"].items():
        assert r["verdict"] == "killed" and r["killers"], name
        assert all(k.split("::")[0] in allowed for k in r["killers"]), (name, r["killers"])
    doc = mt.DOC.read_text()
    assert f"on commit `{rec['commit'][:12]}`" in doc and rec["date"] in doc


def test_the_recorded_killers_run_first(tmp_path):
    (tmp_path / "test_order.py").write_text(
        "import os\n\nORDER = []\n\n\n"
        "def test_a():\n    ORDER.append('a')\n\n\n"
        "def test_b():\n    ORDER.append('b')\n\n\n"
        "def test_c():\n    ORDER.append('c')\n\n\n"
        "def test_last():\n    assert ORDER == ['c', 'a', 'b'], ORDER\n")
    first = tmp_path / "first.txt"
    first.write_text("test_order::test_c\ntest_order::test_gone\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"), MUTANT_FIRST_TESTS=str(first))
    env.pop("PYTEST_ADDOPTS", None)
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "mutant_pytest_plugin",
           "-o", "addopts=", "test_order.py"]
    proc = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    # the twin: without the list, the file's order (c is not first): the same check fails
    env.pop("MUTANT_FIRST_TESTS")
    proc = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1


def test_record_options_refuse_a_partial_run(capsys):
    assert mt.main(["--record", "--only", mt.MUTANTS[0].name]) == 2
    assert mt.main(["--since-record", "--only", mt.MUTANTS[0].name]) == 2
    err = capsys.readouterr().err
    assert "--record is for a complete run" in err and "give one of them" in err


@pytest.mark.parametrize("rec_text", ["", "{", json.dumps({"mutants": []})])
def test_an_unreadable_record_is_no_record(tmp_path, rec_text):
    p = tmp_path / "r.json"
    p.write_text(rec_text)
    assert mt.read_record(p) is None
