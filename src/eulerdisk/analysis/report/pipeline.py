"""``eulerdisk reproduce``: run the cases, measure, test the claims, draw, write."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path

from eulerdisk.analysis.report import claims as _claims  # noqa: F401 (registers the claims in CLAIMS)
from eulerdisk.analysis.report.cases import cases, run_cases
from eulerdisk.analysis.report.claim import CLAIMS, GENERAL_RULE, NUMBER_FORMAT, VERDICTS
from eulerdisk.analysis.report.figures import claim_figures, energy_budget_figure, paper_figures
from eulerdisk.analysis.report.measure import analyse
from eulerdisk.analysis.report.writers import ReportInputs, _json_default, _now, _version, write_html, write_markdown
from eulerdisk.config import ConfigError


def reproduce(out: str | Path, *, quick: bool = False, log: Callable[[str], None] = print) -> dict:
    """Run everything and write ``report.html``, ``report.md``, ``claims.json``, ``figures/``,
    ``disk.wav`` (+ its spectrogram), ``disk.gif`` and ``runs/<case>/`` into ``out``.

    Parameters
    ----------
    out : path
        Output folder (created).
    quick : bool
        Shortened runs and a short animation (a preview; the report says so).
    log : callable
        Progress lines.

    Returns
    -------
    dict
        The content of ``claims.json``.
    """
    from eulerdisk.analysis import animate as an
    from eulerdisk.analysis import sound as snd
    from eulerdisk.analysis import spectral as sp
    from eulerdisk.result import atomic_write_bytes

    t0 = time.perf_counter()
    out = Path(out)
    fig_dir = out / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    case_list = cases(quick)
    log(f"reproduce: {len(case_list)} runs{' (quick)' if quick else ''}")
    runs = run_cases(case_list, log)
    for c in case_list:
        r = runs[c.name]
        d = out / "runs" / c.name
        r.to_netcdf(d / "result.nc")
        atomic_write_bytes(d / "summary.json", r.summary_json().encode())
        atomic_write_bytes(d / "config.toml", r.config.to_toml().encode())
    log("  analysing")
    a = analyse(runs)
    claims = [f(runs, a) for f in CLAIMS]
    for c in claims:
        if c.verdict not in VERDICTS:
            raise AssertionError(c.verdict)
    log("  figures")
    figs = paper_figures(runs, a, fig_dir)
    figs.update(claim_figures(runs, a, claims, fig_dir))
    figs.update(energy_budget_figure(runs, fig_dir))
    log("  sound")
    s = snd.make_sound(runs["pseudosteady"], "w1")
    wav = snd.write_wav(s, out / "disk.wav")
    spec_png = snd.spectrogram_png(s, out / "disk_spectrogram.png",
                                   title=f"Sound of w1, pseudosteady run, {s.speed:g}x speed, pitch x {s.pitch:g}")
    log("  animation")
    ps = runs["pseudosteady"]
    anim = an.animate(ps, out / "disk.gif", fps=8 if quick else 12, speed=1.0, dpi=60 if quick else 72)
    budget = sp.energy_budget(ps)
    wall = time.perf_counter() - t0
    inp = ReportInputs(runs=runs, case_list=case_list, analysis=a, claims=claims, figures=figs, sound=s,
                       sound_files=(wav, spec_png), animation=anim, quick=quick, wall_s=wall, budget=budget)
    data = {
        "title": "Villanueva & Epstein (2005), Vibrations of Euler's disk: claims tested",
        "eulerdisk_version": _version(), "generated": _now(), "quick": quick, "wall_s": wall,
        "number_format": NUMBER_FORMAT, "general_rule": GENERAL_RULE,
        "analysis": {"t_skip_s": a.t_skip, "sigma_beta_per_s": a.sigma_beta,
                     "f_nat_linear_Hz": a.f_nat_lin},
        "runs": {c.name: {"preset": c.preset, "overrides": c.overrides, "purpose": c.purpose,
                          "summary": runs[c.name].summary} for c in case_list},
        "claims": [c.to_json() for c in claims],
        "figures": {k: str(v.relative_to(out)) for k, v in figs.items()},
        "sound": {"file": "disk.wav", "spectrogram": spec_png.name, "speed": s.speed, "pitch": s.pitch, "rate": s.rate,
                  "description": s.describe()},
        "animation": {"file": "disk.gif", "frames": anim.frames, "fps": anim.fps, "exaggerate": anim.exaggerate,
                      "description": anim.describe()},
        "energy_budget": {"dissipated_J": float(budget.dissipated[-1]), "initial_energy_J": float(budget.total[0]),
                          "shares": budget.final_shares(), "balance_error_rel": budget.balance_error_rel},
    }
    log("  writing report")
    atomic_write_bytes(out / "claims.json",
                       (json.dumps(data, indent=2, allow_nan=False, default=_json_default) + "\n").encode())
    atomic_write_bytes(out / "report.md", write_markdown(inp, out).encode())
    atomic_write_bytes(out / "report.html", write_html(inp, out).encode())
    log(f"wrote {out}/report.html, report.md, claims.json ({time.perf_counter() - t0:.1f} s)")
    return data


def check_out_dir(out: Path, force: bool) -> None:
    """The ``run`` command's convention: an existing non-empty folder needs ``--force``."""
    if out.exists() and not out.is_dir():
        raise ConfigError("--out", f"{str(out)!r} exists and is not a folder")
    if out.exists() and any(out.iterdir()) and not force:
        raise ConfigError("--out", f"{str(out)!r} exists and is not empty; pass --force to overwrite it")
