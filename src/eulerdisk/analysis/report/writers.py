"""The report's writers: ``report.md``, the self-contained ``report.html`` (figures, sound and
animation inline) and the JSON encoder of ``claims.json``. They print what the claims hold and
compute nothing of their own."""

from __future__ import annotations

import base64
import datetime as _dt
import html
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from eulerdisk.analysis.report.cases import Case
from eulerdisk.analysis.report.claim import GENERAL_RULE, PARTLY, REPRODUCED, Claim, fmt
from eulerdisk.analysis.report.figures import PAPER_FIGURES
from eulerdisk.analysis.report.measure import Analysis


def _b64(path: Path) -> str:
    return base64.b64encode(Path(path).read_bytes()).decode("ascii")


def _esc(s: str) -> str:
    return html.escape(s, quote=True)


CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1180px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em}h2{margin-top:2em;border-bottom:1px solid #ccc}h3{margin-top:1.6em}
table{border-collapse:collapse;margin:0.6em 0}td,th{border:1px solid #ccc;padding:3px 7px;vertical-align:top;
font-size:0.92em}th{background:#f3f3f3}td.num{text-align:right;font-family:ui-monospace,Menlo,monospace}
.fig{display:grid;grid-template-columns:minmax(0,3fr) minmax(0,2fr);gap:1em;align-items:center;margin:1em 0;
border-top:1px solid #eee;padding-top:0.8em}.fig img{width:100%;height:auto}
.v-reproduced{background:#d8f3d8}.v-partly{background:#fff1c2}.v-not{background:#f8d4d4}
.verdict{font-weight:bold;padding:1px 6px;border-radius:3px}
code{background:#f5f5f5;padding:0 3px}.note{background:#fff8e0;border-left:4px solid #e0b000;padding:0.5em 1em}
"""


def _verdict_class(v: str) -> str:
    return {REPRODUCED: "v-reproduced", PARTLY: "v-partly"}.get(v, "v-not")


@dataclass
class ReportInputs:
    runs: dict[str, Any]
    case_list: list[Case]
    analysis: Analysis
    claims: list[Claim]
    figures: dict[str, Path]
    sound: Any
    sound_files: tuple[Path, Path]
    animation: Any
    quick: bool
    wall_s: float
    budget: Any


def _runs_rows(inp: ReportInputs) -> list[list[str]]:
    rows = []
    for c in inp.case_list:
        r = inp.runs[c.name]
        s = r.summary
        rows.append([c.name, c.preset + ("".join(f", {k}={v}" for k, v in c.overrides.items())), c.purpose,
                     str(s["status"]), fmt(s["t_final_s"]), fmt(s["theta_final_deg"]), fmt(r.config.k_per_s),
                     fmt(s["energy_balance_error_rel"]), fmt(s["wall_s"])])
    return rows


def _model_warnings(inp: ReportInputs) -> list[str]:
    """The runs' ``model_warnings`` (the summary's), one line each, prefixed by the run."""
    return [f"{c.name}: {w}" for c in inp.case_list for w in (inp.runs[c.name].summary.get("model_warnings") or [])]


NO_MODEL_WARNINGS = ("No run left its model's assumptions (the rolling contact's friction ratio within what "
                     "materials give, a thin disk, the quasi-static reduction within its range).")


RUN_HEADERS = ["run", "preset and overrides", "for", "status", "t end (s)", "theta end (deg)", "k (1/s)",
               "energy balance error", "wall (s)"]


def _here_sentence(key: str, inp: ReportInputs) -> str:
    c = {cl.number: cl for cl in inp.claims}
    m = lambda n, k: fmt(c[n].metrics[k].value)  # noqa: E731
    psi_dot = inp.runs["pseudosteady"].dataset["psi_dot"].values
    return {
        "fig03": f"Here: w1/R sags to {m(1, 'w1_qs_over_R')} and vibrates about it with amplitude "
                 f"{m(1, 'vibration_amplitude_over_R')} (claim 1); w1 < 0 in this sign convention.",
        "fig04": f"Here: |psi'|/2 pi grows from {fmt(abs(psi_dot[0]) / 2 / math.pi)} "
                 f"to {fmt(abs(psi_dot[-1]) / 2 / math.pi)} Hz; the forced "
                 f"frequency is {m(3, 'ratio_psi_median')} of it (claim 3).",
        "fig05": f"Here: the friction grows {m(4, 'friction_growth')}x and oscillates at the forced frequency (ratio "
                 f"{m(4, 'ratio_Ft_median')}, claim 4).",
        "fig06": f"Here: N oscillates about m g at the forced frequency (ratio {m(4, 'ratio_N_median')}, claim 4).",
        "fig07": f"Here: a circle of radius {m(5, 'radius_m')} m, RMS deviation {m(5, 'rms_dev_m')} m (claim 5).",
        "fig08": f"Here: vibration {m(6, 'vibration_amplitude_ratio')}x larger, forced frequency ratio "
                 f"{m(6, 'forced_freq_ratio_median')} (claim 6).",
        "fig09": f"Here: the nutation falls to {m(7, 'late_over_early')} of its initial size (claim 7).",
        "fig10": f"Here: large vibrations while the disk rises and falls (nutation up to "
                 f"{m(7, 'nutation_early_max_deg')} deg).",
        "fig11": f"Here: the forced frequency ends at {m(7, 'ratio_psi_median_second_half')} |psi'|/2 pi, as in the "
                 f"pseudosteady run ({m(7, 'ratio_psi_median_pseudosteady')}).",
    }[key]


def _disagreements(inp: ReportInputs) -> list[str]:
    c = {cl.number: cl for cl in inp.claims}
    out = []
    for cl in inp.claims:
        if cl.verdict != REPRODUCED:
            out.append(f"Claim {cl.number} ({cl.title}): {cl.verdict}. {cl.finding}")
    out.append(f"Claim 2 detail: the bending mode's start-up ringing is damped mainly by the dissipative moment d1, "
               f"not by beta (1/e in {fmt(c[2].metrics['startup_efold_s'].value)} s vs "
               f"{fmt(c[2].metrics['startup_efold_no_d1_s'].value)} s with d1 = 0).")
    out.append("Sign: w1 is negative here (the centre sags towards the table, along -a3); the paper's plotted w1/R "
               "may use the opposite sign. psi' < 0 for the pseudosteady start (psi' = -phi' cos theta0).")
    return out


def write_markdown(inp: ReportInputs, folder: Path) -> str:
    """The text of report.md (figures referenced as files beside it)."""
    L = []
    L.append("# Villanueva & Epstein (2005), *Vibrations of Euler's disk*: reproduced and tested\n")
    if inp.quick:
        L.append("> **QUICK MODE: every run is shortened. The numbers and verdicts below are not the paper's cases; "
                 "run `eulerdisk reproduce` without `--quick` for those.**\n")
    L.append(f"Generated by eulerdisk {_version()} on {_now()} in {inp.wall_s:.1f} s (`eulerdisk reproduce`). "
             "Model: docs/model.md; k = sqrt(nu E / (rho c R)) (docs/model.md sec. 7). "
             "Files: `claims.json` (every number), `report.html` (self-contained), `figures/`, `disk.wav`, `disk.gif`, "
             "`runs/*/result.nc`.\n")
    L.append("## Runs\n")
    L.append(_md_table(RUN_HEADERS, _runs_rows(inp)))
    L.append("\n### Where the runs leave their model\n")
    L.extend([f"- **warning:** {w}" for w in _model_warnings(inp)] or [NO_MODEL_WARNINGS])
    L.append("\n## Claims\n")
    L.append(GENERAL_RULE + "\n")
    L.append(_md_table(["#", "docs/model.md sec. 10", "claim", "verdict", "key numbers"],
                       [[str(c.number), c.model_claim, c.title, f"**{c.verdict}**", _key_numbers(c)]
                        for c in inp.claims]))
    L.append("\n### Where the model disagrees with the paper\n")
    for d in _disagreements(inp):
        L.append(f"- {d}")
    L.append("\n## The paper's figures, redrawn\n")
    for key, (num, what, sentence) in PAPER_FIGURES.items():
        L.append(f"**{num}** ({what}). {sentence} {_here_sentence(key, inp)}\n")
        L.append(f"![{num}](figures/{inp.figures[key].name})\n")
    L.append("## The claims in detail\n")
    for c in inp.claims:
        L.append(f"### Claim {c.number}: {c.title}\n")
        L.append(f"*docs/model.md sec. 10, claim {c.model_claim}.* **Verdict: {c.verdict}.**\n")
        L.append(f"- **Paper:** {c.paper}")
        L.append(f"- **Measured by:** {c.measure}")
        L.append(f"- **Rule:** {c.rule}")
        L.append("- **Conditions:** " + "; ".join(f"{n}: {'holds' if h else 'fails'}" for n, h in c.conditions))
        L.append(f"- **Finding:** {c.finding}\n")
        L.append(_md_table(["quantity", "value", "unit", "key in claims.json"],
                           [[m.label, m.text(), m.unit, f"`{k}`"] for k, m in c.metrics.items()]))
        for f in c.figures:
            L.append(f"\n![{f}](figures/{inp.figures[f].name})")
        L.append("")
    L.append("## Energy budget (pseudosteady run)\n")
    L.append(_budget_text(inp) + "\n")
    L.append(f"![energy budget](figures/{inp.figures['energy_budget'].name})\n")
    L.append("## Hear the disk\n")
    L.append(f"`disk.wav`: {inp.sound.describe()}. Spectrogram of the sound: `{inp.sound_files[1].name}`.\n")
    L.append(f"![sound spectrogram]({inp.sound_files[1].name})\n")
    L.append("## See the disk\n")
    L.append(f"`disk.gif`: {inp.animation.describe()}.\n")
    L.append("![animation](disk.gif)\n")
    return "\n".join(L) + "\n"


def _budget_text(inp: ReportInputs) -> str:
    b = inp.budget
    sh = b.final_shares()
    return (f"Energy lost over the run: {fmt(float(b.dissipated[-1]))} J of {fmt(float(b.total[0]))} J "
            f"(balance error {fmt(b.balance_error_rel)}). Shares of the dissipated work: "
            + ", ".join(f"{k} {fmt(100 * v)} %" for k, v in sh.items())
            + f" (trapezoidal split of the sampled powers, {fmt(100 * b.quadrature_error_rel)} % off the solver's "
              f"total). The bending energy is {fmt(float(np.max(b.elastic)))} J at most.")


def _key_numbers(c: Claim) -> str:
    return "; ".join(f"{c.metrics[k].label} = {c.metrics[k].text()}" for k in c.key_metrics if k in c.metrics)


def _md_table(headers: list[str], rows: list[list[str]]) -> str:
    def cell(s):
        return str(s).replace("|", "\\|").replace("\n", " ")

    out = ["| " + " | ".join(map(cell, headers)) + " |", "|" + "---|" * len(headers)]
    out += ["| " + " | ".join(map(cell, r)) + " |" for r in rows]
    return "\n".join(out)


def _html_table(headers: list[str], rows: list[list[str]], num_cols: tuple[int, ...] = ()) -> str:
    h = "<tr>" + "".join(f"<th>{_esc(x)}</th>" for x in headers) + "</tr>"
    body = ""
    for r in rows:
        body += "<tr>" + "".join(
            f"<td class=\"num\">{_esc(str(x))}</td>" if i in num_cols else f"<td>{_esc(str(x))}</td>"
            for i, x in enumerate(r)) + "</tr>"
    return f"<table>{h}{body}</table>"


def write_html(inp: ReportInputs, folder: Path) -> str:
    """The text of report.html: self-contained, figures, sound and animation inline (base64)."""
    P = []

    def img(path: Path, alt: str) -> str:
        return f'<img src="data:image/png;base64,{_b64(path)}" alt="{_esc(alt)}">'

    P.append("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
             "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
             "<link rel=\"icon\" href=\"data:,\">"
             "<title>Vibrations of Euler's disk: reproduced and tested</title>"
             f"<style>{CSS}</style></head><body>")
    P.append("<h1>Villanueva &amp; Epstein (2005), <i>Vibrations of Euler's disk</i>: reproduced and tested</h1>")
    if inp.quick:
        P.append("<p class=\"note\"><b>QUICK MODE: every run is shortened. The numbers and verdicts below are not the "
                 "paper's cases; run <code>eulerdisk reproduce</code> without <code>--quick</code> for those.</b></p>")
    P.append(f"<p>Generated by eulerdisk {_esc(_version())} on {_esc(_now())} in {inp.wall_s:.1f} s "
             "(<code>eulerdisk reproduce</code>). Model: docs/model.md; "
             "k = sqrt(nu E / (rho c R)) (docs/model.md sec. 7). "
             "Every number is also in <code>claims.json</code>.</p>")
    P.append("<h2>Runs</h2>" + _html_table(RUN_HEADERS, _runs_rows(inp), (4, 5, 6, 7, 8)))
    warned = _model_warnings(inp)
    P.append("<h3 id=\"model-warnings\">Where the runs leave their model</h3>"
             + ("<ul class=\"note\">" + "".join(f"<li><b>warning:</b> {_esc(w)}</li>" for w in warned) + "</ul>"
                if warned else f"<p>{_esc(NO_MODEL_WARNINGS)}</p>"))
    P.append("<h2 id=\"claims\">Claims</h2>")
    P.append(f"<p>{_esc(GENERAL_RULE.replace('`', ''))}</p>")
    rows = ""
    for c in inp.claims:
        rows += (f"<tr><td>{c.number}</td><td>{_esc(c.model_claim)}</td><td>{_esc(c.title)}</td>"
                 f"<td class=\"{_verdict_class(c.verdict)}\"><span class=\"verdict\">{_esc(c.verdict)}</span></td>"
                 f"<td>{_esc(_key_numbers(c))}</td></tr>")
    P.append("<table><tr><th>#</th><th>docs/model.md sec. 10</th><th>claim</th><th>verdict</th>"
             "<th>key numbers</th></tr>"
             f"{rows}</table>")
    P.append("<h3>Where the model disagrees with the paper</h3><ul>"
             + "".join(f"<li>{_esc(d)}</li>" for d in _disagreements(inp)) + "</ul>")
    P.append("<h2>The paper's figures, redrawn</h2>")
    for key, (num, what, sentence) in PAPER_FIGURES.items():
        P.append(f"<div class=\"fig\" id=\"{key}\">{img(inp.figures[key], num)}<div><p><b>{_esc(num)}</b> "
                 f"({_esc(what)}).</p><p>{_esc(sentence)}</p><p><i>{_esc(_here_sentence(key, inp))}</i></p>"
                 "</div></div>")
    P.append("<h2>The claims in detail</h2>")
    for c in inp.claims:
        P.append(f"<section id=\"claim-{c.number}\"><h3>Claim {c.number}: {_esc(c.title)}</h3>")
        P.append(f"<p><i>docs/model.md sec. 10, claim {_esc(c.model_claim)}.</i> Verdict: "
                 f"<span class=\"verdict {_verdict_class(c.verdict)}\">{_esc(c.verdict)}</span></p>")
        P.append(f"<p><b>Paper:</b> {_esc(c.paper)}</p><p><b>Measured by:</b> {_esc(c.measure)}</p>"
                 f"<p><b>Rule:</b> {_esc(c.rule)}</p><p><b>Conditions:</b> "
                 + _esc("; ".join(f"{n}: {'holds' if h else 'fails'}" for n, h in c.conditions))
                 + f"</p><p><b>Finding:</b> {_esc(c.finding)}</p>")
        P.append(_html_table(["quantity", "value", "unit", "key in claims.json"],
                             [[m.label, m.text(), m.unit, k] for k, m in c.metrics.items()], (1,)))
        for f in c.figures:
            P.append(f"<p>{img(inp.figures[f], f)}</p>")
        P.append("</section>")
    P.append("<h2>Energy budget (pseudosteady run)</h2>")
    P.append(f"<p>{_esc(_budget_text(inp))}</p><p>{img(inp.figures['energy_budget'], 'energy budget')}</p>")
    wav, spec_png = inp.sound_files
    P.append("<h2 id=\"sound\">Hear the disk</h2>")
    P.append(f"<p>{_esc(inp.sound.describe())}.</p>")
    P.append(f"<audio id=\"disk-audio\" controls preload=\"auto\" src=\"data:audio/wav;base64,{_b64(wav)}\">"
             "Your browser cannot play WAV audio.</audio>")
    P.append(f"<p>{img(spec_png, 'spectrogram of the sound')}</p>")
    P.append("<h2 id=\"animation\">See the disk</h2>")
    P.append(f"<p>{_esc(inp.animation.describe())}.</p>")
    P.append(f"<p><img id=\"disk-animation\" src=\"data:image/gif;base64,{_b64(inp.animation.path)}\" "
             "alt=\"animation of the rolling disk\"></p>")
    P.append("</body></html>")
    return "\n".join(P) + "\n"


def _version() -> str:
    from eulerdisk._version import __version__

    return __version__


def _now() -> str:
    return _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC")


def _json_default(o):
    if isinstance(o, np.floating):
        return None if not math.isfinite(float(o)) else float(o)
    if isinstance(o, np.integer):
        return int(o)
    if isinstance(o, Path):
        return str(o)
    raise TypeError(type(o))
