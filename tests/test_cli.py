"""The command line: `eulerdisk run | presets | equations`, as a user meets it.

Bad input gives exit status 2 and one line on stderr naming the field and the allowed
range (in-process through ``main`` and, for a few cases, as a real subprocess to be sure no
traceback reaches the terminal).  Runs are short (``run.t_end`` of 0.01-0.2 s).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import eulerdisk
from eulerdisk import result as result_mod
from eulerdisk.cli import main
from eulerdisk.config import Config

PRESETS = ("pseudosteady", "pseudosteady-soft", "nonsteady", "toy", "quarter")
# the figures of eulerdisk.analysis.plots.write_figures
FIGURES = {"w1_over_R", "psi_dot_over_k", "friction_force", "normal_force", "contact_path", "theta",
           "friction_ratio", "energy"}
SHORT = ["--set", "run.t_end=0.01", "--no-figures", "--quiet"]


def _run_main(argv):
    """``main(argv)`` with stdout and stderr captured (for module-scoped fixtures)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


def _subprocess(args, **kw):
    return subprocess.run([sys.executable, "-m", "eulerdisk", *args], capture_output=True, text=True,
                          timeout=120, **kw)


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    return json.dumps(v)  # ASCII strings: a valid TOML basic string


def _write_toml(path: Path, data: dict) -> Path:
    """A small independent TOML writer (the one under test is Config.to_toml)."""
    lines = [f"{k} = {_toml_value(v)}" for k, v in data.items() if not isinstance(v, dict)]
    for sec, table in data.items():
        if isinstance(table, dict):
            lines += ["", f"[{sec}]"] + [f"{k} = {_toml_value(v)}" for k, v in table.items()]
    path.write_text("\n".join(lines) + "\n")
    return path


def _preset_file(tmp_path: Path, key: str | None = None, value=None) -> Path:
    """The pseudosteady preset as a TOML file, with ``key`` (section.field) set to ``value``."""
    data = eulerdisk.load_preset("pseudosteady").to_dict()
    if key is not None:
        sec, name = key.split(".")
        data.setdefault(sec, {})[name] = value
    return _write_toml(tmp_path / "case.toml", data)


def _assert_one_line_error(rc, out, err, *needles):
    assert rc == 2
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    line = lines[0]
    assert line.startswith("eulerdisk: error: ")
    for n in needles:
        assert n in line, (n, line)
    assert out == ""


# ---------------------------------------------------------------------------- bad input
B_LIMIT = -0.5 * math.cos(math.radians(20.0)) / 6  # -R cos(theta0)/6 of the pseudosteady preset

BAD_VALUES = [
    # (field, value, fragments of the allowed range the message must show)
    ("disk.radius", 0.0, ["> 0"]),
    ("disk.radius", -0.5, ["> 0"]),
    ("disk.thickness", 0.0, ["> 0"]),
    ("disk.thickness", -0.01, ["> 0"]),
    ("disk.density", 0.0, ["> 0"]),
    ("disk.density", -7860.0, ["> 0"]),
    ("disk.youngs_modulus", 0.0, ["> 0"]),
    ("disk.youngs_modulus", -1e9, ["> 0"]),
    ("disk.thickness", 0.5, ["< disk.radius"]),  # thickness == radius
    ("disk.thickness", 0.7, ["< disk.radius"]),
    ("disk.poisson_ratio", -1.0, ["(-1, 0.5)"]),
    ("disk.poisson_ratio", 0.5, ["(-1, 0.5)"]),
    ("disk.poisson_ratio", 0.7, ["(-1, 0.5)"]),
    ("initial.theta0_deg", 0.0, ["(0, 90)"]),
    ("initial.theta0_deg", 90.0, ["(0, 90)"]),
    ("initial.theta0_deg", -5.0, ["(0, 90)"]),
    ("initial.theta0_deg", 120.0, ["(0, 90)"]),
    ("initial.b", B_LIMIT, ["-disk.radius*cos(theta0)/6"]),
    ("initial.b", -0.1, ["-disk.radius*cos(theta0)/6"]),
    ("dissipation.d1", -1.0, [">= 0"]),
    ("dissipation.d2", -1.0, [">= 0"]),
    ("dissipation.d3", -1.0, [">= 0"]),
    ("dissipation.beta", -1.0, [">= 0"]),
    ("run.t_end", 0.0, ["> 0"]),
    ("run.t_end", -1.0, ["> 0"]),
    ("run.theta_min_deg", 0.0, ["(0, initial.theta0_deg)"]),  # theta = 0: the finite-time singularity
    ("run.theta_min_deg", 20.0, ["(0, initial.theta0_deg)"]),  # theta0 = 20 deg: must be below it
]


@pytest.mark.parametrize("field, value, rng", BAD_VALUES)
def test_run_rejects_bad_value_via_set(tmp_path, capsys, field, value, rng):
    out_dir = tmp_path / "out"
    rc = main(["run", "pseudosteady", "--set", f"{field}={value!r}", "--out", str(out_dir)])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, field, *rng)
    assert not out_dir.exists()


@pytest.mark.parametrize("field, value, rng", BAD_VALUES)
def test_run_rejects_bad_value_in_toml_file(tmp_path, capsys, field, value, rng):
    path = _preset_file(tmp_path, field, value)
    out_dir = tmp_path / "out"
    rc = main(["run", str(path), "--out", str(out_dir)])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, field, *rng)
    assert not out_dir.exists()


def test_radius_below_thickness_names_thickness(tmp_path, capsys):
    rc = main(["run", "pseudosteady", "--set", "disk.radius=0.005", "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "disk.thickness", "< disk.radius")


def test_unknown_key_via_set_suggests_the_right_one(tmp_path, capsys):
    rc = main(["run", "pseudosteady", "--set", "disk.radiuss=1", "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "disk.radiuss", "did you mean 'disk.radius'", "allowed")


def test_unknown_key_in_toml_file_suggests_the_right_one(tmp_path, capsys):
    path = _preset_file(tmp_path, "disk.radiuss", 1.0)
    rc = main(["run", str(path), "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "disk.radiuss", "did you mean 'radius'", "allowed")


def test_unknown_section_in_toml_file(tmp_path, capsys):
    data = eulerdisk.load_preset("pseudosteady").to_dict()
    data["disc"] = {"radius": 0.5}
    path = _write_toml(tmp_path / "case.toml", data)
    rc = main(["run", str(path), "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "disc", "unknown section", "'disk'", "allowed")


def test_unknown_section_via_set(tmp_path, capsys):
    rc = main(["run", "pseudosteady", "--set", "disc.radius=0.5", "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "disc.radius", "unknown section", "'disk'")


def test_non_number_via_set(tmp_path, capsys):
    rc = main(["run", "pseudosteady", "--set", "disk.radius=abc", "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "disk.radius", "'abc' is not a number", "> 0")


def test_non_number_in_toml_file(tmp_path, capsys):
    path = _preset_file(tmp_path, "disk.radius", "abc")
    rc = main(["run", str(path), "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "disk.radius", "'abc' is not a number", "> 0")


@pytest.mark.parametrize("assignment, needle", [
    ("disk=1", "disk"),  # a whole section given a scalar
    ("disk.radius", "section.key=value"),  # no '='
    ("disk.radius=1" + "0" * 400, "disk.radius"),  # too large for a float
    ("disk.radius=nan", "disk.radius"),
    ("model.rigid=maybe", "model.rigid"),
])
def test_other_bad_assignments(tmp_path, capsys, assignment, needle):
    rc = main(["run", "pseudosteady", "--set", assignment, "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, needle)


def test_malformed_toml_file(tmp_path, capsys):
    path = tmp_path / "broken.toml"
    path.write_text("[disk]\nradius = 0.5\nthickness = = 0.01\n")
    rc = main(["run", str(path), "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "broken.toml", "malformed TOML", "line 3")


def test_missing_file(tmp_path, capsys):
    rc = main(["run", str(tmp_path / "nope.toml"), "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "nope.toml", "neither a preset", "pseudosteady")


def test_folder_given_as_config(tmp_path, capsys):
    rc = main(["run", str(tmp_path), "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, str(tmp_path), "folder")


def test_bad_arguments_are_one_line(capsys):
    with pytest.raises(SystemExit) as e:
        main(["run"])
    cap = capsys.readouterr()
    assert e.value.code == 2 and len(cap.err.splitlines()) == 1 and "PRESET_OR_TOML" in cap.err


@pytest.mark.parametrize("case", ["set", "toml", "missing"])
def test_bad_input_as_a_real_subprocess(tmp_path, case):
    out_dir = tmp_path / "out"
    if case == "set":
        args, needles = ["pseudosteady", "--set", "disk.radius=-1"], ["disk.radius", "> 0"]
    elif case == "toml":
        args, needles = [str(_preset_file(tmp_path, "disk.poisson_ratio", 0.7))], ["disk.poisson_ratio", "(-1, 0.5)"]
    else:
        args, needles = [str(tmp_path / "nope.toml")], ["nope.toml"]
    p = _subprocess(["run", *args, "--out", str(out_dir)])
    _assert_one_line_error(p.returncode, p.stdout, p.stderr, *needles)
    assert not out_dir.exists()


# ---------------------------------------------------------------------------- warnings, output folder
def test_thick_disk_warns_once_and_runs(tmp_path, capsys):
    out_dir = tmp_path / "out"
    rc = main(["run", "pseudosteady", "--set", "disk.thickness=0.06", "--set", "run.t_end=0.01", "--no-figures",
               "--out", str(out_dir)])
    cap = capsys.readouterr()
    assert rc == 0
    lines = cap.err.splitlines()
    assert len(lines) == 1, cap.err
    assert "thin-plate" in lines[0] and "0.12" in lines[0] and lines[0].startswith("eulerdisk: warning: ")
    assert (out_dir / "result.nc").is_file()
    assert json.loads((out_dir / "summary.json").read_text())["status"] == "completed"


def test_no_warning_when_the_overrides_make_the_disk_thin(tmp_path, capsys):
    path = _preset_file(tmp_path, "disk.thickness", 0.06)  # thick in the file ...
    rc = main(["run", str(path), "--set", "disk.thickness=0.01", *SHORT, "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    assert rc == 0
    assert cap.err == ""  # ... but not as run


def test_existing_output_folder_is_kept_without_force(tmp_path, capsys):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    (out_dir / "notes.txt").write_text("mine")
    (out_dir / "result.nc").write_bytes(b"old")
    rc = main(["run", "pseudosteady", *SHORT, "--out", str(out_dir)])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "--out", "--force")
    assert sorted(p.name for p in out_dir.iterdir()) == ["notes.txt", "result.nc"]
    assert (out_dir / "notes.txt").read_text() == "mine"
    assert (out_dir / "result.nc").read_bytes() == b"old"


def test_force_overwrites_and_drops_stale_figures(tmp_path, capsys):
    out_dir = tmp_path / "out"
    (out_dir / "figures").mkdir(parents=True)
    (out_dir / "figures" / "old.png").write_bytes(b"old")
    (out_dir / "result.nc").write_bytes(b"old")
    rc = main(["run", "pseudosteady", *SHORT, "--force", "--out", str(out_dir)])
    capsys.readouterr()
    assert rc == 0
    assert (out_dir / "result.nc").read_bytes() != b"old"
    assert not (out_dir / "figures").exists()
    assert json.loads((out_dir / "summary.json").read_text())["status"] == "completed"


def test_empty_output_folder_is_used(tmp_path, capsys):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    assert main(["run", "pseudosteady", *SHORT, "--out", str(out_dir)]) == 0
    assert (out_dir / "summary.json").is_file()


def test_output_path_that_is_a_file(tmp_path, capsys):
    f = tmp_path / "afile"
    f.write_text("x")
    rc = main(["run", "pseudosteady", *SHORT, "--out", str(f)])
    cap = capsys.readouterr()
    _assert_one_line_error(rc, cap.out, cap.err, "--out", "not a folder")
    assert f.read_text() == "x"


# ---------------------------------------------------------------------------- a real run and its files
@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    out_dir = tmp_path_factory.mktemp("run") / "pseudosteady"
    rc, out, err = _run_main(["run", "pseudosteady", "--set", "run.t_end=0.2", "--out", str(out_dir)])
    return {"rc": rc, "out": out, "err": err, "dir": out_dir,
            "cfg": eulerdisk.load_preset("pseudosteady").replace({"run.t_end": 0.2})}


def test_run_succeeds_and_reports(short_run):
    assert short_run["rc"] == 0
    # nothing but, if this is the first run since the kernels changed, numba's compile notice
    assert [ln for ln in short_run["err"].replace("\r", "\n").splitlines() if ln.strip() and "compil" not in ln] == []
    out = short_run["out"]
    assert "pseudosteady: status completed" in out and "t = 0.2 s" in out
    assert f"wrote {short_run['dir']}/result.nc, summary.json, config.toml and {len(FIGURES)} figures" in out


def test_run_writes_the_files(short_run):
    d = short_run["dir"]
    assert {p.name for p in d.iterdir()} == {"result.nc", "summary.json", "config.toml", "figures"}
    pngs = {p.stem: p for p in (d / "figures").glob("*.png")}
    assert set(pngs) == FIGURES
    for p in pngs.values():
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert p.stat().st_size > 1000
    assert not list(d.rglob(".*.tmp")) and not list(d.rglob(".*"))  # no temporary files left


def test_summary_json_has_every_key_with_its_type(short_run):
    summary = json.loads((short_run["dir"] / "summary.json").read_text())
    assert set(summary) == set(result_mod.SUMMARY_KEYS)
    float_or_null = (float, type(None))
    types = {
        "status": str, "message": str, "t_final_s": float, "theta_final_deg": float,
        "contact_lost_at_s": float_or_null, "min_normal_force_N": float, "max_friction_ratio": float_or_null,
        "energy_balance_error_rel": float_or_null, "rhs_evaluations": int, "steps": int, "wall_s": float,
        "k_per_s": float, "method": str, "eulerdisk_version": str, "model_warnings": list,
    }
    for key in result_mod.SUMMARY_KEYS:
        expected = types.get(key, (int, float, str, type(None)))  # keys added since: JSON scalars
        assert isinstance(summary[key], expected), (key, summary[key])
        assert not isinstance(summary[key], bool), key
    assert summary["status"] == "completed" and summary["message"] == ""
    assert summary["contact_lost_at_s"] is None
    assert summary["model_warnings"] == []  # a thin disk, |F_t|/N < 0.3, the full model
    assert isinstance(summary["max_friction_ratio"], float) and isinstance(summary["energy_balance_error_rel"], float)
    assert summary["t_final_s"] == 0.2
    assert 19.0 < summary["theta_final_deg"] < 21.0
    assert summary["rhs_evaluations"] > summary["steps"] > 0
    assert summary["min_normal_force_N"] > 0
    assert 0 <= summary["energy_balance_error_rel"] < 1e-6
    # k from its definition sqrt(nu E / (rho c R)) with the paper's numbers, and the paper's
    # printed 38 383 1/s (tests/test_closed_forms.py derives both)
    k = math.sqrt(0.30 * 193e9 / (7860.0 * 0.01 * 0.5))
    assert summary["k_per_s"] == pytest.approx(k, rel=1e-15)
    assert summary["k_per_s"] == pytest.approx(38383, abs=0.5)
    assert summary["method"] in ("dop853", "radau")
    assert summary["eulerdisk_version"] == eulerdisk.__version__


def test_result_nc_has_units_long_names_and_provenance(short_run):
    cfg = short_run["cfg"]
    with xr.open_dataset(short_run["dir"] / "result.nc") as ds:
        ds.load()
    assert set(result_mod.VARIABLES) <= set(ds.data_vars)
    for name in [*ds.data_vars, *ds.coords]:
        attrs = ds[name].attrs
        assert isinstance(attrs.get("units"), str), name
        assert isinstance(attrs.get("long_name"), str) and attrs["long_name"], name
    for name, (units, long_name) in result_mod.VARIABLES.items():
        assert ds[name].attrs["units"] == units and ds[name].attrs["long_name"] == long_name
    assert ds["t"].attrs["units"] == "s"
    assert ds["theta"].attrs["units"] == "rad" and ds["normal_force"].attrs["units"] == "N"
    t = ds["t"].values
    assert t[0] == 0.0 and t[-1] == 0.2 and np.all(np.diff(t) > 0)
    assert np.all(np.isfinite(ds["theta"].values))
    assert Config.from_dict(tomllib.loads(ds.attrs["config"])) == cfg
    assert float(ds.attrs["k_per_s"]) == pytest.approx(math.sqrt(0.30 * 193e9 / (7860.0 * 0.01 * 0.5)), rel=1e-15)
    assert ds.attrs["eulerdisk_version"] == eulerdisk.__version__


def test_config_toml_is_the_resolved_config(short_run):
    text = (short_run["dir"] / "config.toml").read_text()
    assert Config.from_toml(short_run["dir"] / "config.toml") == short_run["cfg"]
    assert "t_end = 0.2" in text


def test_rerun_from_config_toml_is_bit_for_bit(short_run, tmp_path, capsys):
    old_dir = short_run["dir"]
    new_dir = tmp_path / "again"
    rc = main(["run", str(old_dir / "config.toml"), "--no-figures", "--out", str(new_dir)])
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    assert cap.out.startswith("pseudosteady: status completed")  # named after the folder of config.toml
    assert (new_dir / "config.toml").read_text() == (old_dir / "config.toml").read_text()
    with xr.open_dataset(old_dir / "result.nc") as a, xr.open_dataset(new_dir / "result.nc") as b:
        a.load()
        b.load()
    assert set(a.variables) == set(b.variables)
    assert a.sizes["t"] == b.sizes["t"] > 100
    for name in a.variables:
        assert np.array_equal(a[name].values, b[name].values), name
    assert a.attrs["config"] == b.attrs["config"]
    old_s = json.loads((old_dir / "summary.json").read_text())
    new_s = json.loads((new_dir / "summary.json").read_text())
    for key in ("status", "t_final_s", "theta_final_deg", "rhs_evaluations", "steps", "energy_balance_error_rel"):
        assert old_s[key] == new_s[key], key


# ---------------------------------------------------------------------------- presets, equations
@pytest.mark.filterwarnings("ignore::eulerdisk.config.ThinPlateWarning")  # toy, quarter: expected
def test_presets_lists_one_line_each_with_its_description(capsys):
    assert main(["presets"]) == 0
    cap = capsys.readouterr()
    lines = cap.out.splitlines()
    assert len(lines) == len(PRESETS)
    by_name = {line.split()[0]: line for line in lines}
    assert set(by_name) == set(PRESETS)
    for name in PRESETS:
        desc = eulerdisk.load_preset(name).description
        assert desc and desc in by_name[name]
    assert "steel disk" in by_name["pseudosteady"]
    assert "E halved" in by_name["pseudosteady-soft"]
    assert "Nonsteady" in by_name["nonsteady"]
    assert "toy" in by_name["toy"] and "quarter" in by_name["quarter"]
    assert cap.err == ""


EQUATION_TITLES = [
    "# Kinetic energy T", "# Gravity Vg", "# Bending energy Ve", "# Holonomic constraint",
    "# No-slip: velocity of the material point at P, x component",
    "# No-slip: velocity of the material point at P, z component",
    "# Dissipative generalised force Q_theta", "# Dissipative generalised force Q_w1",
    "# Contact generalised force Q_x1", "# Contact generalised force Q_w1",
]


def test_equations_plain(capsys):
    assert main(["equations"]) == 0
    cap = capsys.readouterr()
    out = cap.out
    for title in EQUATION_TITLES:
        assert title in out, title
    assert out.count("\n# ") + out.startswith("# ") == 4 + 3 + 7 + 7
    assert "g*m*(w1(t)*cos(theta(t)) + 2*z1(t))" in out  # Vg
    assert "-R*sin(theta(t)) + z1(t)" in out  # the holonomic constraint
    assert "sgn" in out and "d1" in out and "beta" in out  # the dissipative forces
    assert "lambda1" in out and "lambda3" in out  # the contact forces
    assert "pi*E*c" in out  # Ve
    assert "Traceback" not in cap.err


def test_equations_latex(capsys):
    assert main(["equations", "--latex"]) == 0
    out = capsys.readouterr().out
    for title in EQUATION_TITLES:
        assert title in out, title
    assert "\\frac" in out and "\\sin{\\left(\\theta{\\left(t \\right)} \\right)}" in out
    assert "\\pi E c^{3}" in out and "\\nu" in out  # Ve
    assert "\\lambda_{1}" in out and "\\operatorname{sgn}" in out


# ---------------------------------------------------------------------------- Ctrl-C
def test_ctrl_c_writes_the_partial_result(tmp_path):
    """SIGINT while integrating: exit 130, the partial result written with status interrupted.

    With d1 = d2 = 0 the disk never falls.  run.t_end = 400 s (as first planned) takes under a
    second to integrate, so the signal would land while the outputs are written; a long
    t_end with a coarse output grid keeps the integrator busy instead.
    """
    out_dir = tmp_path / "out"
    err_path = tmp_path / "stderr.txt"
    args = [sys.executable, "-m", "eulerdisk", "run", "pseudosteady", "--set", "run.t_end=1e5",
            "--set", "run.output_dt=1", "--set", "run.theta_min_deg=0.0001", "--set", "dissipation.d2=0",
            "--set", "dissipation.d1=0", "--out", str(out_dir)]
    with open(err_path, "w") as err_file:
        p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=err_file, text=True)
        try:
            # the progress bar appears once the integrator has been running for 2 s
            deadline = time.monotonic() + 300  # allow for a cold numba cache
            while "simulated" not in err_path.read_text():
                assert p.poll() is None, err_path.read_text()
                assert time.monotonic() < deadline, "the run did not start computing"
                time.sleep(0.1)
            time.sleep(0.5)
            p.send_signal(signal.SIGINT)
            out, _ = p.communicate(timeout=60)
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()
    err = err_path.read_text()
    assert p.returncode == 130, err
    assert "Traceback" not in err
    assert "eulerdisk: interrupted: partial result" in err
    assert "status interrupted" in out
    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert "interrupted" in summary["message"]
    assert 0 < summary["t_final_s"] < 1e5
    with xr.open_dataset(out_dir / "result.nc") as ds:
        t_last = float(ds["t"].values[-1])
        status = ds.attrs["status"]
    assert t_last == summary["t_final_s"]
    assert status == "interrupted"
    assert Config.from_toml(out_dir / "config.toml").run.t_end == 1e5


def test_ctrl_c_while_writing_figures(tmp_path, capsys, monkeypatch):
    import eulerdisk.analysis.plots as plots

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(plots, "write_figures", interrupted)
    out_dir = tmp_path / "out"
    rc = main(["run", "pseudosteady", "--set", "run.t_end=0.01", "--out", str(out_dir)])
    cap = capsys.readouterr()
    assert rc == 130
    assert "status completed" in cap.out
    assert len(cap.err.splitlines()) == 1 and "interrupted while writing the figures" in cap.err
    assert json.loads((out_dir / "summary.json").read_text())["status"] == "completed"
    assert (out_dir / "result.nc").is_file() and (out_dir / "config.toml").is_file()


# ---------------------------------------------------------------------------- solver failure
def test_exception_inside_the_solver_is_one_line_exit_1(tmp_path, capsys, monkeypatch):
    import eulerdisk.simulation as simulation

    def crash(*a, **k):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(simulation, "simulate", crash)
    rc = main(["run", "pseudosteady", "--out", str(tmp_path / "o")])
    cap = capsys.readouterr()
    assert rc == 1
    assert len(cap.err.splitlines()) == 1 and "solver failed" in cap.err and "ZeroDivisionError" in cap.err


# theta_min 1e-9 deg: below where the step size underflows at the finite-time singularity
FALL_FLAT = ["--set", "run.theta_min_deg=1e-9", "--set", "run.t_end=40"]
# the same fall, quicker: from 5 deg, with loose tolerances (about 1 s instead of 70 s)
FALL_FLAT_FAST = [*FALL_FLAT, "--set", "initial.theta0_deg=5", "--set", "solver.rtol=1e-6",
                  "--set", "solver.atol=1e-6"]


def test_falling_flat_ends_failed(tmp_path):
    """Falling flat to 1e-9 deg: the finite-time singularity (theta ~ (t0 - t)^2) is not reached,
    the step size underflows first, at theta ~ 4e-6 deg (t = 9.744 s; the same on every run, and
    required by the test below too), so the run ends ``failed`` with its partial result."""
    out_dir = tmp_path / "out"
    p = _subprocess(["run", "pseudosteady", *FALL_FLAT_FAST, "--no-figures", "--out", str(out_dir)])
    assert "Traceback" not in p.stderr
    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["status"] == "failed"
    assert "step size underflow" in summary["message"]
    assert 1e-9 < summary["theta_final_deg"] < 1e-3  # well into the fall, above theta_min
    assert summary["t_final_s"] > 0
    assert p.returncode == 1
    assert "solver failed" in p.stderr and "partial result" in p.stderr
    with xr.open_dataset(out_dir / "result.nc") as ds:
        assert ds.attrs["status"] == "failed"
        assert float(ds["t"].values[-1]) == summary["t_final_s"]


def test_falling_flat_does_not_print_a_traceback(tmp_path):
    p = _subprocess(["run", "pseudosteady", *FALL_FLAT_FAST, "--no-figures", "--quiet",
                     "--out", str(tmp_path / "out")])
    assert "Traceback" not in p.stderr
    assert p.returncode == 1
    warning, failed = p.stderr.splitlines()  # the fall needs |F_t|/N = 89 (model_warnings), then the failure
    assert warning.startswith("eulerdisk: warning: friction ratio |F_t|/N reaches ")
    assert failed.startswith("eulerdisk: solver failed: ")
