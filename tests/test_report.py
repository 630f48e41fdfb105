"""`eulerdisk reproduce`: every figure, claim and file; the printed numbers are claims.json's;
the verdicts follow from the numbers by the stated rules; and the full-length claims themselves."""

from __future__ import annotations

import html as html_lib
import json
import math
import re
from html.parser import HTMLParser
from pathlib import Path

import pytest

import eulerdisk
from eulerdisk import cli
from eulerdisk.analysis import report as rp

PAPER_FIGS = [f"fig{n:02d}" for n in range(3, 12)]


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    d = tmp_path_factory.mktemp("reproduce")
    assert cli.main(["reproduce", "--quick", "--out", str(d), "--quiet", "--force"]) == 0
    return d


@pytest.fixture(scope="module")
def data(out):
    return json.loads((out / "claims.json").read_text())


def printed(v) -> str:
    """How the report must print a value: 4 significant digits (written out again here)."""
    if v is None:
        return "n/a"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int) or isinstance(v, str):
        return str(v)
    return format(v, ".4g")


def test_every_file_exists(out, data):
    for name in ("report.html", "report.md", "claims.json", "disk.wav", "disk.gif", "disk_spectrogram.png"):
        assert (out / name).stat().st_size > 100, name
    assert set(PAPER_FIGS) <= set(data["figures"])
    for key, rel in data["figures"].items():
        assert (out / rel).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", key
    for run in ("pseudosteady", "soft", "nonsteady", "long", "no_d1"):
        r = eulerdisk.Result.from_netcdf(out / "runs" / run / "result.nc")
        assert r.summary["status"] in ("completed", "theta_min")
        assert data["runs"][run]["summary"]["t_final_s"] == pytest.approx(float(r.dataset["t"].values[-1]))
    assert data["quick"] is True


def test_claims_are_complete_and_verdicts_follow_the_stated_rule(data):
    claims = data["claims"]
    assert [c["number"] for c in claims] == list(range(1, 13))
    assert [c["model_md_claim"] for c in claims] == ["1", "1", "2", "3", "4", "5", "6", "7", "7", "7", "7", "5"]
    for c in claims:
        assert c["verdict"] in rp.VERDICTS
        assert c["paper"] and c["measure"] and c["rule"] and c["finding"] and c["metrics"] and c["conditions"]
        holds = [x["holds"] for x in c["conditions"]]
        if c["number"] in (5, 8, 11):  # graded: the first condition is the strong one
            expect = "reproduced" if holds[0] else ("partly" if holds[1] else "not reproduced")
        else:
            expect = "reproduced" if all(holds) else ("partly" if any(holds) else "not reproduced")
        assert c["verdict"] == expect, c["number"]


def test_conditions_follow_from_the_numbers(data):
    """Each rule re-applied here to the numbers in claims.json."""
    m = {c["number"]: {k: v["value"] for k, v in c["metrics"].items()} for c in data["claims"]}
    cond = {c["number"]: [x["holds"] for x in c["conditions"]] for c in data["claims"]}
    assert cond[1] == [m[1]["vibration_relative"] >= 0.01, m[1]["second_half_over_first_half"] >= 0.5]
    assert cond[2][0] == (m[2]["f_nat_contrast"] >= 10 and abs(m[2]["f_nat_rel_diff"]) <= 0.02)
    assert cond[2][2] == (m[2]["natural_over_forced_amplitude"] < 1)
    assert cond[3] == [m[3]["spearman_f_theta"] <= -0.9, 0.95 <= m[3]["ratio_psi_median"] <= 1.05,
                       0.9 <= m[3]["ratio_psi_p5"] and m[3]["ratio_psi_p95"] <= 1.1]
    assert cond[4][:3] == [0.95 <= m[4]["ratio_N_median"] <= 1.05, 0.95 <= m[4]["ratio_Ft_median"] <= 1.05,
                           m[4]["friction_growth"] >= 2]
    assert cond[4][3] == (m[4]["mu_0p5_first_s"] is not None)
    assert cond[5] == [m[5]["rms_dev_rel"] <= 0.05, m[5]["rms_dev_rel"] <= 0.2]
    assert cond[6] == [m[6]["vibration_amplitude_ratio"] >= 1.2, abs(m[6]["forced_freq_ratio_median"] - 1) <= 0.02]
    assert cond[7][0] == (m[7]["late_over_early"] <= 0.1)
    assert cond[7][1] == (abs(m[7]["ratio_psi_median_second_half"] / m[7]["ratio_psi_median_pseudosteady"] - 1)
                          <= 0.05)
    assert cond[8] == [m[8]["contact_lost_at_s"] is not None, m[8]["min_N_over_mg"] <= 0.1]
    assert cond[11] == [m[11]["contact_lost_at_s"] is not None, m[11]["min_N_after_startup_over_mg"] <= 0.1]
    assert cond[12] == [m[12]["rim_deflection_ratio"] >= 1.2, abs(m[12]["pitch_ratio_worst"] - 1) <= 0.02]


def _md_sections(text: str) -> dict[int, str]:
    parts = re.split(r"^### Claim (\d+):", text, flags=re.M)
    return {int(parts[i]): parts[i + 1].split("\n## ")[0] for i in range(1, len(parts), 2)}


class _Sections(HTMLParser):
    """Text and table rows of each <section id="claim-N">, and every <img>/<audio> src."""

    def __init__(self):
        super().__init__()
        self.cur, self.text, self.rows, self.srcs, self.tags = None, {}, {}, [], []
        self.cell = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append((tag, a))
        if tag == "section" and a.get("id", "").startswith("claim-"):
            self.cur = int(a["id"].split("-")[1])
            self.text[self.cur], self.rows[self.cur] = "", []
        if self.cur is not None and tag == "tr":
            self.rows[self.cur].append([])
        if self.cur is not None and tag == "td":
            self.cell = ""
        if tag in ("img", "audio", "script", "link", "source", "video", "iframe") and ("src" in a or "href" in a):
            self.srcs.append((tag, a.get("src") or a.get("href")))

    def handle_endtag(self, tag):
        if tag == "section":
            self.cur = None
        if tag == "td" and self.cell is not None and self.cur is not None:
            self.rows[self.cur][-1].append(self.cell)
            self.cell = None

    def handle_data(self, d):
        if self.cur is not None:
            self.text[self.cur] += d
        if self.cell is not None:
            self.cell += d


def test_report_prints_claims_json_values(out, data):
    md = _md_sections((out / "report.md").read_text())
    p = _Sections()
    p.feed((out / "report.html").read_text())
    assert sorted(md) == sorted(p.text) == list(range(1, 13))
    for c in data["claims"]:
        n = c["number"]
        for key, v in c["metrics"].items():
            s = printed(v["value"])
            assert _md_row(md[n], key) == s, (n, key, s)
            html_rows = {r[3]: r[1] for r in p.rows[n] if len(r) == 4}
            assert html_rows[key] == s, (n, key, s)
        assert c["verdict"] in md[n] and c["verdict"] in p.text[n]
    # the summary table and the headline verdicts
    text = (out / "report.md").read_text()
    for c in data["claims"]:
        assert re.search(rf"^\| {c['number']} \| {c['model_md_claim']} \| .* \| \*\*{c['verdict']}\*\* \|", text, re.M)
    assert rp.GENERAL_RULE in text


def _md_row(section: str, key: str) -> str:
    """The value cell of the metrics-table row of ``key`` in a claim's markdown section."""
    for line in section.splitlines():
        if line.endswith(f"| `{key}` |"):
            cells = re.split(r"(?<!\\) \| ", line.strip("| "))
            return cells[1]
    raise AssertionError(key)


def test_every_paper_figure_is_redrawn_beside_its_sentence(out, data):
    text = (out / "report.md").read_text()
    html = (out / "report.html").read_text()
    for key in PAPER_FIGS:
        num, what, sentence = rp.PAPER_FIGURES[key]
        assert sentence in text and f"figures/{data['figures'][key].split('/')[-1]}" in text
        block = re.search(rf'<div class="fig" id="{key}"><img src="data:image/png;base64,[A-Za-z0-9+/=]+"'
                          rf' alt="{re.escape(num)}"><div>(.*?)</div></div>', html, re.S)
        assert block and sentence in html_lib.unescape(block.group(1)), key
    assert "k t" in text and "E R c" in text and "w1/R" in text  # the paper's scalings


def test_html_is_self_contained(out):
    p = _Sections()
    p.feed((out / "report.html").read_text())
    assert p.srcs
    for tag, src in p.srcs:
        assert src.startswith("data:"), (tag, src[:60])
    kinds = [s.split(";")[0] for _, s in p.srcs]
    assert kinds.count("data:image/png") >= 9 + 8 and "data:image/gif" in kinds and "data:audio/wav" in kinds
    audio = [a for t, a in p.tags if t == "audio"]
    assert len(audio) == 1 and "controls" in audio[0]


def test_quick_banner_and_refusing_a_non_empty_folder(out, capsys):
    assert "QUICK MODE" in (out / "report.md").read_text() and "QUICK MODE" in (out / "report.html").read_text()
    assert cli.main(["reproduce", "--quick", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--force" in err


def test_full_length_claims():
    """The paper's cases at full length (runs and claims, no figures): the verdicts and key numbers
    the README reports. Fails if the physics or an estimator changes what the report says."""
    case_list = [c for c in rp.cases(quick=False)]
    runs = rp.run_cases(case_list, log=lambda s: None)
    a = rp.analyse(runs)
    claims = [f(runs, a) for f in rp.CLAIMS]
    verdicts = [c.verdict for c in claims]
    assert verdicts == ["reproduced", "reproduced", "partly", "reproduced", "reproduced", "reproduced",
                        "reproduced", "not reproduced", "not reproduced", "reproduced", "not reproduced", "reproduced"]
    m = {c.number: {k: v.value for k, v in c.metrics.items()} for c in claims}
    assert m[2]["f_nat_spectrum_Hz"] == pytest.approx(84.34, rel=0.02)
    assert 0.76 < m[3]["ratio_psi_median"] < 0.81 and m[3]["best_tracker"] == "nutation_scaled"
    assert m[3]["ratio_nutation_scaled_median"] == pytest.approx(1.0, abs=0.03)
    assert m[6]["forced_freq_ratio_median"] == pytest.approx(1.0, abs=0.01)
    assert m[8]["status"] == "theta_min" and m[8]["theta_end_deg"] == pytest.approx(0.01, rel=1e-6)
    assert m[8]["t_end_s"] == pytest.approx(19.03, abs=0.01)
    assert m[8]["contact_lost_at_s"] is None and m[8]["min_N_after_startup_over_mg"] > 0.9
    assert math.isfinite(m[4]["mu_1_stays_s"]) and m[4]["mu_1_stays_s"] < 16
    # claim 9: the paper's disk with friction slips (at once for mu = 0.2) and never lifts off
    assert m[9]["slip_onset_s_0.2"] < 1e-3
    assert m[9]["slip_onset_s_0.4"] == pytest.approx(8.317, abs=0.01)
    assert m[9]["slip_onset_s_0.8"] == pytest.approx(12.571, abs=0.01)
    assert all(m[9][f"first_flight_s_{mu}"] is None for mu in ("0.2", "0.4", "0.8"))
    # claim 10: the toy and the quarter (mu = 0.5) slip for 38-46 % of their spin, end as they roll
    assert m[10]["slip_onset_s_toy"] == pytest.approx(37.125, abs=0.01)
    assert m[10]["slip_onset_s_quarter"] == pytest.approx(6.781, abs=0.01)
    assert m[10]["sliding_fraction_toy"] == pytest.approx(0.457, abs=0.01)
    assert m[10]["sliding_fraction_quarter"] == pytest.approx(0.379, abs=0.01)
    assert m[10]["end_exponent_toy"] == pytest.approx(2.004, abs=0.01)
    assert m[10]["end_exponent_rolling_toy"] == pytest.approx(2.022, abs=0.01)
    # claims 11, 12: the free plate's modes: no lift-off before 0.5 deg, the modes at n |psi'|; E/2 the same pitch
    assert m[11]["status"] == "theta_min" and m[11]["contact_lost_at_s"] is None
    assert m[11]["min_N_after_startup_over_mg"] == pytest.approx(0.973, abs=0.005)
    assert 0.99 < m[11]["mode_over_n_psi_min"] <= m[11]["mode_over_n_psi_max"] < 1.01
    assert m[12]["rim_deflection_ratio"] == pytest.approx(2.03, abs=0.02)
    assert abs(m[12]["pitch_ratio_worst"] - 1) < 0.005


def test_the_claims_are_registered_functions_named_by_what_they_claim():
    """The report package's contract: every claim is one registered function, numbered 1..n in
    the order of ``claims.py``, named by its claim (no ``claimN``), and every figure it lists has
    a drawer; a claim listing a figure without one is a clear error, not a missing image."""
    from eulerdisk.analysis.report import claims as claims_module
    from eulerdisk.analysis.report import figures

    names = [f.__name__ for f in rp.CLAIMS]
    assert names == [n for n, v in vars(claims_module).items() if v in rp.CLAIMS]
    assert len(set(names)) == len(names) == 12
    assert not any(re.fullmatch(r"claim\d+", n) for n in names)
    assert "vibration_is_initiated" in names and "forced_frequency_tracks_contact_point" in names
    with pytest.raises(ValueError, match="registered twice"):
        rp.register(rp.CLAIMS[0])
    fake = rp.Claim(9, "-", "a claim with a figure nobody draws", "", "", "", figures=["c9_nothing"])
    with pytest.raises(KeyError, match="c9_nothing"):
        figures.claim_figures({}, None, [fake], Path("."))


def test_the_runs_model_warnings_are_in_both_reports(out, data):
    """Every run's ``model_warnings`` (the summary's) is printed under the runs, in report.md and
    report.html; the quick nonsteady start needs |F_t|/N = 1.01 of its rolling contact."""
    lines = [f"{run}: {w}" for run, r in data["runs"].items() for w in r["summary"]["model_warnings"]]
    assert any(line.startswith("nonsteady: friction ratio |F_t|/N reaches") for line in lines)
    md = (out / "report.md").read_text()
    page = html_lib.unescape((out / "report.html").read_text())
    assert "### Where the runs leave their model" in md and "Where the runs leave their model</h3>" in page
    for line in lines:
        assert f"- **warning:** {line}" in md
        assert f"<li><b>warning:</b> {line}</li>" in page
