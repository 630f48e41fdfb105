"""The runs the report needs: the paper's three cases and the runs beyond them, as data."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Case:
    """One simulation the report needs."""

    name: str
    preset: str
    overrides: dict[str, Any]
    purpose: str


#: claim 9: the friction coefficients of the Coulomb runs of the paper's case A, and where they end
FRICTION_MUS = (0.2, 0.4, 0.8)
FRICTION_THETA_MIN_DEG = 0.5


#: claim 10: the real disks' presets with Coulomb contact, the friction coefficient (an estimate, not a
#: measurement: docs/contact.md) and the theta window [deg] of the end-of-spin fit
REAL_DISKS = ("toy", "quarter")
REAL_DISK_MU = 0.5
END_FIT_DEG = (0.02, 0.5)
ROLLING = {"contact.model": "rolling"}
#: claims 11 and 12: the paper's case A and its softer disk with the free plate's modes (model.basis =
#: free-plate, the modes up to (1,1); the regularised moment law, which that basis runs)
FREE_PLATE = {"model.basis": "free-plate", "dissipation.sgn": "tanh"}


def _coulomb(mu: float) -> dict[str, Any]:
    return {"contact.model": "coulomb", "contact.mu": mu}


def cases(quick: bool = False) -> list[Case]:
    """The runs: the paper's three cases, the pseudosteady case continued to theta = 0.01 deg
    (claim 8), a 1 s pseudosteady run with ``d1 = 0`` (to see what damps the bending mode,
    claim 2), the pseudosteady case with Coulomb contact for each of ``FRICTION_MUS`` (claim 9), and
    the toy and the quarter, rolling and with Coulomb contact, to the end of their spin (claim 10), and
    the pseudosteady case and its softer disk with the free plate's modes (claims 11 and 12).
    ``quick`` shortens every run (for tests and previews; the verdicts then mean little)."""
    if quick:
        return [
            Case("pseudosteady", "pseudosteady", {"run.t_end": 3.0}, "Figs 3-7, claims 1-5 (shortened)"),
            Case("soft", "pseudosteady-soft", {"run.t_end": 3.0}, "Fig 8, claim 6 (shortened)"),
            Case("nonsteady", "nonsteady", {"run.t_end": 3.0}, "Figs 9-11, claim 7 (shortened)"),
            Case("long", "pseudosteady", {"run.t_end": 3.5, "run.theta_min_deg": 0.01},
                 "claim 8: the pseudosteady run continued (shortened)"),
            Case("no_d1", "pseudosteady", {"run.t_end": 0.5, "dissipation.d1": 0.0},
                 "claim 2: the bending mode's damping without d1 (shortened)"),
            *[Case(f"friction_{mu:g}", "pseudosteady", {**_coulomb(mu), "run.t_end": 3.0},
                   f"claim 9: Coulomb contact, mu = {mu:g} (shortened)") for mu in FRICTION_MUS],
            *[Case(f"{d}_{m}", d, {**(ROLLING if m == "rolling" else _coulomb(REAL_DISK_MU)), "run.t_end": 2.0},
                   f"claim 10: the {d}, {m} contact (shortened)") for d in REAL_DISKS for m in ("rolling", "coulomb")],
            Case("free_plate", "pseudosteady", {**FREE_PLATE, "run.t_end": 3.0},
                 "claim 11: the free plate's modes (shortened)"),
            Case("free_plate_soft", "pseudosteady-soft", {**FREE_PLATE, "run.t_end": 3.0},
                 "claim 12: the softer disk with the free plate's modes (shortened)"),
        ]
    return [
        Case("pseudosteady", "pseudosteady", {}, "Figs 3-7, claims 1-5: the paper's Sec. III.A, 16 s"),
        Case("soft", "pseudosteady-soft", {}, "Fig 8, claim 6: E halved, 8 s"),
        Case("nonsteady", "nonsteady", {}, "Figs 9-11, claim 7: the paper's Sec. III.B, 16 s"),
        Case("long", "pseudosteady", {"run.t_end": 40.0, "run.theta_min_deg": 0.01},
             "claim 8: the pseudosteady run continued until theta = 0.01 deg (or contact is lost)"),
        Case("no_d1", "pseudosteady", {"run.t_end": 1.0, "dissipation.d1": 0.0},
             "claim 2: the first second with d1 = 0, to separate the damping of the bending mode by beta"),
        *[Case(f"friction_{mu:g}", "pseudosteady",
               {**_coulomb(mu), "run.t_end": 40.0, "run.theta_min_deg": FRICTION_THETA_MIN_DEG},
               f"claim 9: the pseudosteady case with Coulomb contact, mu = {mu:g}, to theta = "
               f"{FRICTION_THETA_MIN_DEG:g} deg") for mu in FRICTION_MUS],
        *[Case(f"{d}_{m}", d, ROLLING if m == "rolling" else _coulomb(REAL_DISK_MU),
               f"claim 10: the {d} preset to the end of its spin, " + (
                   "rolling (the paper's contact)" if m == "rolling" else f"Coulomb contact, mu = {REAL_DISK_MU:g} "
                   "(as the preset is)"))
          for d in REAL_DISKS for m in ("rolling", "coulomb")],
        Case("free_plate", "pseudosteady", {**FREE_PLATE, "run.t_end": 40.0},
             "claim 11: the pseudosteady case with the free plate's modes up to (1,1), to theta = 0.5 deg"),
        Case("free_plate_soft", "pseudosteady-soft", FREE_PLATE,
             "claim 12: the softer disk (Fig. 8) with the free plate's modes up to (1,1), 8 s"),
    ]


def run_cases(case_list: list[Case], log: Callable[[str], None] = print) -> dict[str, Any]:
    """Simulate every case; returns ``{name: Result}``."""
    from eulerdisk._presets import load_preset
    from eulerdisk.simulation import simulate

    out = {}
    for c in case_list:
        cfg = load_preset(c.preset)
        if c.overrides:
            cfg = cfg.replace(c.overrides)
        r = simulate(cfg)
        s = r.summary
        log(f"  run {c.name:13s} {s['status']:10s} t = {s['t_final_s']:.4g} s, theta = {s['theta_final_deg']:.4g} deg, "
            f"{s['wall_s']:.2f} s wall")
        out[c.name] = r
    return out
