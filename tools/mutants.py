"""Mutation checks of the model: do the physics tests catch a wrong model?

Each mutant is a named physics mistake written as a textual patch (``old -> new``) of one file
of ``src/eulerdisk/model/``.  For each one this script

1. copies the package source, the tests and ``pyproject.toml`` into a temporary directory and
   applies the patch there (the patch must match exactly once in the pristine source, so a
   refactor of ``model/`` makes the script fail loudly instead of silently testing nothing);
2. regenerates the numeric kernels in the copy (``python -m eulerdisk.codegen`` with the copy
   first on ``PYTHONPATH``: the generator writes ``core/_generated.py`` next to itself); skipped for a
   mutant of a file outside ``model/`` (``../core/...``, ``../plate.py``, ``../basis.py``), which cannot
   change the generated kernels;
3. runs the physics test modules against the copy in a subprocess (``PYTHONPATH`` = the copy,
   ``NUMBA_CACHE_DIR`` = a directory of that mutant only, so no compiled mutant ever reaches
   the real caches), and records from pytest's JUnit XML which tests failed: the killers.

The self-regression (``tests/test_regression.py``, the package's own stored output) and the
codegen byte checks (``tests/test_codegen.py``, the committed ``_generated.py``) are not run:
a mutant must be killed by a test that checks physics.  An unmutated copy is run first the same
way (the baseline); a test that fails there would "kill" every mutant, so the script stops.

A kill is a failed assertion; timeouts (``mutant_pytest_plugin``: 60 s per test, 30 s after two
timeouts), the memory cap (6 GiB per process) and other exceptions are listed but do not count.
It prints the table (mutant, what it changes, killed by) and exits 1 if a mutant survives (or has
only such failures), 2 if the script could not do its job (a patch that does not apply, a
generator failure, a failing baseline, a run over its time limit).  docs/mutants.md has the list,
the table of a real run and the measured times.

    python tools/mutants.py              # all mutants, 2 at a time, every killer recorded
    python tools/mutants.py --list       # the mutants and what they change
    python tools/mutants.py --only d3_ignored --only damping_doubled --keep
    python tools/mutants.py --first-killer           # stop each mutant at its first failed assertion
    python tools/mutants.py --markdown table.md      # also write the table as Markdown
"""

from __future__ import annotations

import argparse
import datetime
import hashlib
import json
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import kernel_cache  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MODEL = Path("src/eulerdisk/model")
#: the last complete run (every mutant): its commit, date, verdicts, killers and times. CI's bounded
#: stage (``--since-record``) reads it; a complete run with ``--record`` writes it, and the table
#: between the markers of docs/mutants.md
RECORD = ROOT / "tools" / "mutants_record.json"
DOC = ROOT / "docs" / "mutants.md"
TABLE_BEGIN = "<!-- mutants-record: begin (written by tools/mutants.py --record) -->"
TABLE_END = "<!-- mutants-record: end -->"

#: the physics test modules run against every mutant, the fast and broad ones first (with
#: ``--first-killer`` a mutant stops at its first failure); measured times in docs/mutants.md
TEST_MODULES = (
    "tests/test_modal_quasistatic.py",
    "tests/test_modal_contact.py",
    "tests/test_modal.py",
    "tests/test_plate.py",
    "tests/test_stick.py",
    "tests/test_newton_euler.py",
    "tests/test_contact.py",
    "tests/test_second_routes.py",
    "tests/test_mutant_killers.py",
    "tests/test_energy.py",
    "tests/test_steady.py",
    "tests/test_frequency.py",
    "tests/test_constraints.py",
    "tests/test_symmetry.py",
    "tests/test_end_of_spin.py",
    "tests/test_solver.py",
    "tests/test_closed_forms.py",
    "tests/test_model.py",
)
#: left out of the CI-sized run, added by ``--full``: they compare the package's integrators (the
#: compiled Radau IIA against DOP853 and scipy) and cost a numba compilation of Radau per mutant
FULL_ONLY_TESTS = ("tests/test_solver.py::test_radau_agrees_with_dop853_on_a_stiff_disk",)
FULL_EXTRA_MODULES = ("tests/test_radau.py",)
#: modules that check only these model files, symbolically (no kernels): not run for mutants of
#: other files, which they cannot see (test_model imports model.kinematics and model.energies only)
#: test_modal_quasistatic checks the quasi-static reduction of the free plate's modes (core/outputs.py's
#: quasi_static_modal), run first for that file's mutants;
#: test_modal checks the floating-frame kernel of several modes (core/modal.py, basis.py) and its run
#: (modal.py), run first for their mutants; test_modal_contact its contact states (core/modal_contact.py,
#: modal_contact.py), before test_modal for their mutants; test_plate checks the free plate's modes (plate.py);
#: test_stick checks the exact moment law, whose numerics are core/stick.py's and, in sliding,
#: core/free.py's (the other mutants are regularised-law mistakes it cannot see, and it is first
#: so that its mutants die at once)
ONLY_FOR_FILES = {"tests/test_modal_quasistatic.py": ("../core/outputs.py",),
                  "tests/test_modal_contact.py": ("../core/modal_contact.py", "../modal_contact.py"),
                  "tests/test_modal.py": ("../core/modal.py", "../core/modal_contact.py", "../basis.py",
                                          "../modal.py"),
                  "tests/test_plate.py": ("../plate.py",),
                  "tests/test_model.py": ("kinematics.py", "energies.py"),
                  "tests/test_stick.py": ("../core/stick.py", "../core/free.py")}
#: never run against a mutant: they compare with the package's own stored output or files
EXCLUDED_MODULES = ("tests/test_regression.py", "tests/test_codegen.py")
#: text that would betray a comparison with stored output inside a selected module
STORED_OUTPUT_MARKERS = ("regression.json", "_generated.py", "MODEL_HASH", "model_hash")


@dataclass(frozen=True)
class Mutant:
    """A physics mistake: replace ``old`` by ``new`` (exactly one match) in ``MODEL / file`` (a
    file of ``model/``, or of ``core/`` written ``../core/...``: the contact's numerics)."""

    name: str
    file: str
    old: str
    new: str
    what: str


MUTANTS: tuple[Mutant, ...] = (
    Mutant("ve_poisson_factor", "energies.py",
           "D = E * c**3 / (12 * (1 - nu**2))", "D = E * c**3 / (12 * (1 - nu))",
           "Ve: plate rigidity D = E c^3 / (12 (1 - nu)) instead of 12 (1 - nu^2): bending stiffness x (1 + nu) = 1.3"),
    Mutant("t_coupling_dropped", "energies.py",
           "            if mom == 0:\n", "            if mom == 0 or (i, j) == (0, 4):\n",
           "T: the coupling m/2 r1' . (w1 a3)' of the centre's motion and the bending mode dropped"),
    Mutant("t_deflection_not_rotating", "energies.py",
           "        (w1 * a3).diff(s.t),\n", "        w1.diff(s.t) * a3,\n",
           "T: the deflection's velocity (w1 a3)' taken as w1' a3 (its rotation with the disk lost)"),
    Mutant("rotary_inertia_lost", "energies.py",
           'mom = mom * p["rotary"]', 'mom = mom * 0 * p["rotary"]',
           "T: the rotary inertia of the thickness (m c^2/24 |a3'|^2) lost when model.rotary_inertia is on"),
    Mutant("gravity_full_deflection", "energies.py",
           "z = z1 + (A * sp.Matrix([X, Y, Z + w1 * f]))[2]", "z = z1 + (A * sp.Matrix([X, Y, Z + w1]))[2]",
           "Vg: every point lifted by the full w1 instead of w1 f (the centre of mass at w1, not w1/2)"),
    Mutant("d3_ignored", "energies.py",
           'd = (p["d1"], p["d2"], p["d3"])', 'd = (p["d1"], p["d2"], 0 * p["d3"])',
           "dissipative moment: the d3 component (about the vertical e3) ignored"),
    Mutant("d1_sign", "energies.py",
           'd = (p["d1"], p["d2"], p["d3"])', 'd = (-p["d1"], p["d2"], p["d3"])',
           "dissipative moment: the d1 component (about e1) with the wrong sign: it drives theta'"),
    Mutant("damping_doubled", "energies.py",
           'Q[6] += -p["beta"] * qd[6]', 'Q[6] += -2 * p["beta"] * qd[6]',
           "structural damping: Q_w1 = -2 beta w1' instead of -beta w1'"),
    Mutant("air_moment_about_e1", "energies.py",
           "row.append(sp.simplify(-om[1] * sp.diff(om[1], qd[k])))",
           "row.append(sp.simplify(-om[0] * sp.diff(om[0], qd[k])))",
           "air model: the viscous moment about e1 (line of nodes, theta') instead of e2"),
    Mutant("air_moment_doubled", "energies.py",
           "row.append(sp.simplify(-om[1] * sp.diff(om[1], qd[k])))",
           "row.append(sp.simplify(-2 * om[1] * sp.diff(om[1], qd[k])))",
           "air model: the viscous moment twice Moffatt's (-2 c (omega . e2) e2)"),
    Mutant("rolling_axes_swapped", "energies.py",
           "row = [sp.simplify(-sgn(om[i]) * sp.diff(om[i], qd[k])) for i in range(3)]",
           "row = [sp.simplify(-sgn(om[i]) * sp.diff(om[i], qd[k])) for i in (1, 0, 2)]",
           "rolling resistance: mu1 acts about e2 and mu2 about e1 (unit moments 0 and 1 swapped)"),
    Mutant("contact_gamma_sign", "kinematics.py",
           "gamma = -psi", "gamma = psi",
           "contact point: rim parameter gamma_P = +psi instead of -psi (P not the lowest rim point)"),
    Mutant("no_slip_geometric_point", "kinematics.py",
           "return sp.simplify(r1d + omega_tilde * contact_point_offset(s))",
           "return sp.simplify(r1d + contact_point_offset(s).diff(s.t))",
           "constraint: d(rP)/dt = 0 for the geometric contact point instead of the material point at P"),
    Mutant("e2_is_e1", "kinematics.py",
           "e2 = sp.Matrix([-sp.sin(phi), sp.cos(phi), 0])", "e2 = sp.Matrix([sp.cos(phi), sp.sin(phi), 0])",
           "omega . e2 taken along e1: the d2, mu2 and air moments act about the line of nodes e1"),
    Mutant("contact_output_reflected", "equations.py",
           "off = _to_plain(contact_point_offset(s), sub)", "off = -_to_plain(contact_point_offset(s), sub)",
           "output only: the reported contact point rP = r1 - (rP - r1), the top of the rim (dynamics right)"),
    Mutant("eom_gravity_lost", "equations.py",
           "- sp.diff(T, q[i]) + sp.diff(V, q[i])", "- sp.diff(T, q[i]) + sp.diff(Ve, q[i])",
           "Lagrange's equations: dVg/dq dropped (gravity kept in the printed energy only)"),
    Mutant("fr_no_bdot", "equations.py",
           "fr = (Bc.T * (Qc - hc - Mc * Bdc))", "fr = (Bc.T * (Qc - hc))",
           "reduction: the term -B^T M B' u (rate of change of the constraint elimination) dropped"),
    Mutant("contact_cdq_dropped", "equations.py",
           "sp.expand(sum(sp.diff(C[i, k], q[j]) * qd[j] * qd[k] for j in range(n) for k in range(n)))",
           "sp.expand(0 * sum(sp.diff(C[i, k], q[j]) * qd[j] * qd[k] for j in range(n) for k in range(n)))",
           "unreduced contact: the acceleration of P's material point without (dC/dt) q' (sliding's normal "
           "constraint and its normal force wrong)"),
    Mutant("sliding_friction_pushes", "../core/free.py",
           "out[k] = C[2, k] - mu * (sx * C[0, k] + sy * C[1, k])",
           "out[k] = C[2, k] + mu * (sx * C[0, k] + sy * C[1, k])",
           "sliding: the friction force along the slip (+mu N s) instead of against it"),
    Mutant("flight_keeps_the_moment", "../core/free.py",
           "    if state == SLIDING:\n        if not exact:",
           "    if True:\n        if not exact:",
           "flight: the dissipative moment (a contact moment) still acting with the disk off the table"),
    Mutant("flight_damping_lost", "../core/free.py",
           "    Q[6] -= p[10] * yf[13]  # structural damping",
           "    Q[6] -= 0 * p[10] * yf[13]  # structural damping",
           "sliding and flight: the structural damping of the bending mode lost"),
    Mutant("polar_slip_turns_backwards", "../core/free.py",
           "dy[7] = (sx * ay - sy * ax) / y[6]",
           "dy[7] = (sy * ax - sx * ay) / y[6]",
           "sliding, polar form: the slip direction turns against the tangential acceleration of P"),
    Mutant("failed_slip_unseen", "../core/integrate.py",
           "g[4] = max(along + 0.5 * p[P_V_BLEND], g[2])",
           "g[4] = 1.0",
           "sliding: a slip that reverses before reaching v_stick is not ended (the blended direction "
           "is undefined where v_P = -v_blend s0)"),
    Mutant("restitution_wrong_mass", "../core/contact.py",
           "r = -e * vn / W[2, 2]", "r = -e * vn / W[0, 0]",
           "impact: the restitution impulse with the tangential effective mass instead of the normal one"),
    Mutant("contact_force_no_bdot", "equations.py",
           "qdd_of_ud = Bc * sp.Matrix(ud) + Bdc", "qdd_of_ud = Bc * sp.Matrix(ud)",
           "contact force: q'' = B u' without B' u (centripetal acceleration of the centre lost in lambda)"),
    Mutant("stick_release_backwards", "../core/stick.py",
           "p[P_MOMENT_MODE + i] = -1.0 if moment[i] > 0 else 1.0",
           "p[P_MOMENT_MODE + i] = 1.0 if moment[i] > 0 else -1.0",
           "exact moment law: a sticking component whose multiplier reaches its bound slips against the "
           "direction the multiplier drives it (the moment then pushes its rate)"),
    Mutant("stick_multiplier_sign", "../core/stick.py",
           "A[k, n + a] = -B[k, i]", "A[k, n + a] = B[k, i]",
           "exact moment law: the sticking constraint's multiplier enters the equations with the wrong "
           "sign (the motion is the same while it sticks; the moment reported and the release are not)"),
    Mutant("stick_omega3_rate_lost", "../core/stick.py",
           "r[2] = -sth * y[7] * y[8]", "r[2] = 0.0",
           "exact moment law: d/dt (phi' + psi' cos theta) without the -sin(theta) theta' psi' term "
           "(a sticking spin about the vertical drifts)"),
    Mutant("stick_sliding_constraint_sign", "../core/free.py",
           "w = C[2, k] if a == 0 else B[k, stick[a - 1]]", "w = C[2, k] if a == 0 else -B[k, stick[a - 1]]",
           "exact moment law, sliding: the sticking constraint's row as B_i . q'' = r_i (the rate of a "
           "sticking e2 or e3 component drifts)"),
    Mutant("stick_sliding_slip_pushes", "../core/free.py",
           "f[k] -= d[i] * sgn[i] * B[k, i]", "f[k] += d[i] * sgn[i] * B[k, i]",
           "exact moment law, sliding: a slipping component's moment along its rate instead of against it"),
    Mutant("stick_sliding_rolling_resistance_lost", "../core/free.py",
           "X[1, k] -= mus[i] * sgn[i] * B[k, i]", "X[1, k] -= 0.0 * mus[i] * sgn[i] * B[k, i]",
           "exact moment law, sliding: the slipping components' rolling resistance mu_i N lost"),
    Mutant("plate_twist_sign", "../plate.py",
           "shear = [-x**3 * Jp - (1.0 - nu) * n * n * (x * Jp - J),",
           "shear = [-x**3 * Jp + (1.0 - nu) * n * n * (x * Jp - J),",
           "free plate: the twisting moment's part of the Kirchhoff edge shear with the wrong sign (J_n column)"),
    Mutant("plate_moment_poisson", "../plate.py",
           "moment = [x * x * Jpp + nu * (x * Jp - n * n * J),",
           "moment = [x * x * Jpp + (1.0 - nu) * (x * Jp - n * n * J),",
           "free plate: the radial bending moment's Poisson term with 1 - nu instead of nu (J_n column)"),
    Mutant("plate_shape_coefficient_sign", "../plate.py",
           "c_scaled = -m[0, 0] / m[0, 1]", "c_scaled = m[0, 0] / m[0, 1]",
           "free plate: the I_n coefficient of the shape with the wrong sign (the roots right, the shapes "
           "violate the edge conditions)"),
    Mutant("plate_frequency_radius_power", "../plate.py",
           "/ (density * thickness)) / radius**2", "/ (density * thickness)) / radius",
           "free plate: omega = lam^2 / a sqrt(D / (rho h)) instead of lam^2 / a^2 (wrong scaling with size)"),
    Mutant("modal_contact_shift_dropped", "../core/modal.py",
           "rho[i] = R * eP[i] + W * a3[i] - Wa * cot * e1[i]", "rho[i] = R * eP[i] + W * a3[i]",
           "several modes: the deformed rim's contact point not shifted along the rim (delta = 0) in the "
           "equations, while the rolling condition keeps it"),
    Mutant("modal_sin_member_rim", "../core/modal.py",
           "    return shape_row[SHAPE_RIM] * math.sin(n * alpha)\n",
           "    return shape_row[SHAPE_RIM] * math.cos(n * alpha)\n",
           "several modes: the sin member's deflection at P taken as the cos member's in the constraint's "
           "columns (the contact force drives the wrong shape)"),
    Mutant("modal_centrifugal_sign", "../core/modal.py",
           "f[r] -= (S * acc - mj * q[j] * wperp2 +", "f[r] -= (S * acc + mj * q[j] * wperp2 +",
           "several modes: the modes' centrifugal term (d T / d q_j of mu |omega_perp|^2 / 2) with the wrong sign"),
    Mutant("modal_mean_gravity_lost", "../core/modal.py",
           "b_theta += eP[i] * (a10[i] + g * Z[i])", "b_theta += eP[i] * a10[i]",
           "floating frame: the gravity of a shape with a mean (the paraboloid's centre-of-mass shift) lost "
           "from the theta equation"),
    Mutant("modal_damping_power_lost", "../core/modal.py",
           "        power -= cj * qd[j] * qd[j]\n", "",
           "several modes: the modal damping's power left out of the dissipated work"),
    Mutant("modal_air_lever_once", "../core/modal.py",
           "Q_psi -= c_air * pd * sth * sth", "Q_psi -= c_air * pd * sth",
           "several modes, model air: the moment's generalised force on psi with sin(theta) once, not twice "
           "((omega . e2) d(omega . e2)/d psi' = psi' sin^2 theta)"),
    Mutant("modal_rolling_resistance_static_normal", "../core/modal.py",
           "A[r, c] = (K[r, c] if r <= c else K[c, r]) - gm[r] * L_tr[2, c]",
           "A[r, c] = K[r, c] if r <= c else K[c, r]",
           "several modes, rolling resistance: the moments scaled by the normal force without its "
           "acceleration part (N = F . Z taken as its velocity and gravity terms only)"),
    Mutant("modal_rolling_resistance_power_lost", "../core/modal.py",
           "        power += normal * (gm[0] * fd + gm[1] * td + gm[2] * pd)\n", "",
           "several modes, rolling resistance: its power left out of the dissipated work"),
    Mutant("modal_event_bisection_reversed", "../core/modal_contact.py",
           "            if g_mid[e] > 0.0:\n                lo = mid",
           "            if g_mid[e] <= 0.0:\n                lo = mid",
           "several modes: the bisection that locates an event on a step's dense output (both integrators') "
           "keeps the wrong half (the event placed at the step's end, not at the crossing)"),
    Mutant("modal_free_rim_rate_lost", "../core/modal_contact.py",
           "            J[i, 3 + c] = -Bv[i, c]\n",
           "            J[i, 3 + c] = -Bv[i, c] if c < 3 else 0.0\n",
           "several modes, unreduced: the deflection rate W' a3 left out of the velocity of the material point "
           "at the contact point (the contact force then does no work on the modes)"),
    Mutant("modal_free_mean_coupling_lost", "../core/modal_contact.py",
           "        M[i, 3] = s * sth * e1[i]\n", "        M[i, 3] = 0.0\n",
           "several modes, unreduced: the centre's inertial coupling to the heading through the shapes' mean "
           "(r1' . s a3_phi phi') lost from the mass matrix"),
    Mutant("modal_flight_keeps_the_moments", "../core/modal_contact.py",
           "free_system(yf, pm, shapes, mode != FLIGHT, M, f, J, a10, info)",
           "free_system(yf, pm, shapes, True, M, f, J, a10, info)",
           "several modes, flight: the contact's dissipative moments kept acting off the table"),
    Mutant("modal_friction_with_the_slip", "../core/modal_contact.py",
           "            d0 = -cp[CP_MU_K] * sx\n            d1 = -cp[CP_MU_K] * sy\n",
           "            d0 = cp[CP_MU_K] * sx\n            d1 = cp[CP_MU_K] * sy\n",
           "several modes, sliding: Coulomb's friction along the slip instead of against it"),
    Mutant("modal_friction_power_lost", "../core/modal_contact.py",
           "    dy[13 + 2 * k] = -info[I_FRICTION_POWER]\n", "    dy[13 + 2 * k] = 0.0\n",
           "several modes, sliding: the friction's power left out of the integrated work"),
    Mutant("modal_impact_rigid_effective_mass", "../modal_contact.py",
           "    Mi_Jt = np.linalg.solve(M, J.T)\n",
           "    Mi_Jt = np.zeros_like(J.T)\n    Mi_Jt[:6] = np.linalg.solve(M[:6, :6], J[:, :6].T)\n",
           "several modes, impact: the impulse's effective mass of the rigid disk (the modes take no share)"),
    Mutant("basis_stiffness_in_hertz", "../basis.py",
           "K = mass * mode.omega**2", "K = 4.0 * mass * mode.omega**2",
           "free-plate basis: each mode's stiffness four times too large (its frequency doubled)"),
    Mutant("modal_steady_start_pair_turned_back", "../modal.py",
           "v[jc], v[js] = a * c + b * s_, b * c - a * s_", "v[jc], v[js] = a * c - b * s_, b * c + a * s_",
           "steady modal start: each cos/sin pair turned to psi0 the wrong way (the travelling wave away from "
           "the contact point)"),
    Mutant("quasi_static_modal_load_normal_only", "../core/outputs.py",
           "    load = fx * math.sin(phi) * st - fy * math.cos(phi) * st + fz * math.cos(theta)\n",
           "    load = fz * math.cos(theta)\n",
           "quasi-static modes: the friction's part of the contact force's load along the disk's normal lost"),
    Mutant("quasi_static_modal_rate_reversed", "../core/outputs.py",
           "            QD[i, j] = 0.5 * (plus[j] - minus[j]) / dt\n",
           "            QD[i, j] = 0.5 * (minus[j] - plus[j]) / dt\n",
           "quasi-static modes: the rolling samples' rates of the coordinates with the wrong sign"),
    Mutant("stick_omega2_axis_sign", "../core/stick.py",
           "B[2, 1] = -sth  # omega_2", "B[2, 1] = sth  # omega_2",
           "exact moment law: the moment about e2 acts on psi with the wrong sign (it drives the rolling "
           "instead of braking it)"),
)


class ScriptError(RuntimeError):
    """The script could not do its job (not a verdict on a mutant)."""


def check_patches(mutants: tuple[Mutant, ...] | list[Mutant]) -> None:
    """Each patch must match exactly once in the pristine model source, and names be unique."""
    names = [m.name for m in mutants]
    if len(set(names)) != len(names):
        raise ScriptError(f"duplicate mutant names: {names}")
    for m in mutants:
        text = (ROOT / MODEL / m.file).read_text()
        n = text.count(m.old)
        if n != 1:
            raise ScriptError(f"mutant {m.name}: the text to replace occurs {n} times in {MODEL / m.file} "
                              f"(must be exactly once; has model/ been refactored?):\n    {m.old!r}")
        if m.old == m.new:
            raise ScriptError(f"mutant {m.name}: old and new text are the same")


def check_test_selection(modules: tuple[str, ...]) -> None:
    """The selected modules exist, exclude the stored-output checks and do not read stored output."""
    for mod in modules:
        if mod in EXCLUDED_MODULES:
            raise ScriptError(f"{mod} compares against stored output and must not judge a mutant")
        path = ROOT / mod
        if not path.is_file():
            raise ScriptError(f"test module {mod} not found")
        text = path.read_text()
        for marker in STORED_OUTPUT_MARKERS:
            if marker in text:
                raise ScriptError(f"{mod} mentions {marker!r}: it may compare against stored output")


@dataclass
class Outcome:
    """What happened to one mutant (or the baseline, ``mutant is None``)."""

    mutant: Mutant | None
    failed: list[str] = field(default_factory=list)  # test ids that failed or errored
    n_tests: int = 0
    kernels_changed: bool = True
    error: str = ""  # the script's failure (patch, codegen, timeout, no report)
    codegen_s: float = 0.0
    tests_s: float = 0.0
    workdir: str = ""
    compiled_modules: tuple[str, ...] = ()  # core modules whose kernels the copy compiles itself

    @property
    def label(self) -> str:
        return self.mutant.name if self.mutant else "baseline (unmutated)"


def _copy_tree(dest: Path) -> None:
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.nbi", "*.nbc", ".pytest_cache")
    shutil.copytree(ROOT / "src" / "eulerdisk", dest / "src" / "eulerdisk", ignore=ignore)
    shutil.copytree(ROOT / "tests", dest / "tests", ignore=ignore)
    shutil.copy2(ROOT / "pyproject.toml", dest / "pyproject.toml")


def _kernel_body(path: Path) -> str:
    """The generated file without the lines that carry the model hash."""
    return "\n".join(ln for ln in path.read_text().splitlines() if "model-hash" not in ln and "MODEL_HASH" not in ln)


def _junit_failures(xml_path: Path) -> tuple[list[str], int]:
    """Failed or errored test ids (``module::name``) and the number of test cases in a JUnit XML.

    A failure that is not an assertion is marked: ``(timeout)`` for the per-test wall-clock
    limit, ``(memory)`` for the memory limit, ``(error: Type)`` for another exception."""
    root = ET.parse(xml_path).getroot()
    failed, n = [], 0
    for case in root.iter("testcase"):
        n += 1
        bad = case.find("failure")
        if bad is None:
            bad = case.find("error")
        if bad is None:
            continue
        module = case.get("classname", "").rsplit(".", 1)[-1]
        tid = f"{module}::{case.get('name')}"
        msg = (bad.get("message") or "") + "\n" + (bad.text or "")[-3000:]
        if "MutantTestTimeout" in msg:
            tid += " (timeout)"
        elif "MemoryError" in msg:
            tid += " (memory)"
        elif not re.search(r"\bAssertionError\b|^E\s+assert\b|Failed: DID NOT RAISE", msg, flags=re.M):
            m = re.search(r"^E\s+(?:[\w.]+\.)?(\w+(?:Error|Exception|Warning|Exit))\b", msg, flags=re.M)
            if m is None:
                m = re.search(r"\b(\w+(?:Error|Exception|Warning))\b", bad.get("message") or "")
            tid += f" (error: {m.group(1) if m else 'not an assertion'})"
        failed.append(tid)
    return failed, n


def _verbose_failures(log: str) -> list[str]:
    """Failed test ids from pytest ``-v`` progress lines (used when a run was cut short)."""
    out = []
    for m in re.finditer(r"^tests/(test_\w+)\.py::(\S+) (FAILED|ERROR)", log, flags=re.M):
        out.append(f"{m.group(1)}::{m.group(2)}")
    return out


#: the subprocesses running now (killed, with their process groups, if the script is interrupted)
_RUNNING: set[subprocess.Popen] = set()
_RUNNING_LOCK = threading.Lock()


def _with_memory_limit(cmd: list[str], gigabytes: float) -> list[str]:
    """``cmd`` run with its address space capped (a mutant whose spin never ends would otherwise grow
    its output buffers until the machine runs out of memory); a wrapper that sets the limit and
    ``exec``s, rather than a ``preexec_fn``, which is unsafe in a threaded parent."""
    lim = int(gigabytes * 2**30)
    wrapper = (f"import os, resource, sys; resource.setrlimit(resource.RLIMIT_AS, ({lim}, {lim})); "
               "os.execv(sys.argv[1], sys.argv[1:])")
    return [sys.executable, "-c", wrapper, *cmd]


def _run(cmd: list[str], env: dict, cwd: Path, timeout: float, log: Path, memory_gb: float) -> tuple[int | None, str]:
    """Run ``cmd`` in its own process group; returns (exit code or None on timeout, output)."""
    with open(log, "w") as fh:
        proc = subprocess.Popen(_with_memory_limit(cmd, memory_gb), cwd=cwd, env=env, stdout=fh,
                                stderr=subprocess.STDOUT, start_new_session=True)
        with _RUNNING_LOCK:
            _RUNNING.add(proc)
        try:
            rc = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            _kill(proc)
            rc = None
        finally:
            with _RUNNING_LOCK:
                _RUNNING.discard(proc)
    return rc, log.read_text()


def _kill(proc: subprocess.Popen) -> None:
    """Kill ``proc``'s process group (it was started in a session of its own)."""
    try:
        os.killpg(proc.pid, 9)
    except ProcessLookupError:
        pass
    proc.wait()


def kill_running() -> None:
    with _RUNNING_LOCK:
        procs = list(_RUNNING)
    for proc in procs:
        _kill(proc)


@dataclass(frozen=True)
class Limits:
    """Per-step wall time [s], per-test wall time [s] (30 s after two timeouts of a mutant:
    ``mutant_pytest_plugin``) and address space per process [GiB]."""

    step_s: float = 1800.0
    test_s: float = 60.0
    memory_gb: float = 6.0


def pytest_selection(full: bool, mutant: Mutant | None = None) -> list[str]:
    """pytest's arguments selecting the tests for ``mutant`` (``None``: the baseline, all of them):
    the modules, and the deselected tests unless ``full``."""
    args = [m for m in TEST_MODULES
            if mutant is None or m not in ONLY_FOR_FILES or mutant.file in ONLY_FOR_FILES[m]]
    if full:
        return args + list(FULL_EXTRA_MODULES)
    for node in FULL_ONLY_TESTS:
        args += ["--deselect", node]
    return args


def run_one(mutant: Mutant | None, full: bool, limits: Limits, first_killer: bool, keep: bool,
            first_tests: list[str] | None = None, only_tests: list[str] | None = None) -> Outcome:
    """Copy, patch, regenerate and run the selected tests on one mutant (``None``: the baseline).

    ``first_tests`` (``test_module::test[case]``) run before the others (the recorded killers);
    ``only_tests`` replaces the selection (the bounded stage's baseline: the tests that killed)."""
    out = Outcome(mutant)
    tag = mutant.name if mutant else "baseline"
    work = Path(tempfile.mkdtemp(prefix=f"eulerdisk-mutant-{tag}-"))
    out.workdir = str(work)
    try:
        _copy_tree(work)
        src = work / "src"
        generated = src / "eulerdisk" / "core" / "_generated.py"
        before = _kernel_body(generated)
        if mutant is not None:
            target = src / "eulerdisk" / "model" / mutant.file
            text = target.read_text()
            if text.count(mutant.old) != 1:
                raise ScriptError(f"patch does not apply exactly once to {target}")
            target.write_text(text.replace(mutant.old, mutant.new))
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([str(src), str(ROOT / "tools")])
        env["MUTANT_TEST_TIMEOUT"] = str(limits.test_s)
        env["NUMBA_CACHE_DIR"] = str(work / "numba-cache")
        env["PYTHONDONTWRITEBYTECODE"] = "1"
        env.pop("PYTEST_ADDOPTS", None)
        # regenerate; first make sure that the copy, not an installed package, is imported. The
        # kernels are generated from model/ alone: a mutant of another file (core/, plate.py, basis.py)
        # leaves them as they are, and its ~45 s of generation is skipped (the baseline's run shows
        # that regenerating the pristine model reproduces the committed kernels)
        if mutant is None or not mutant.file.startswith("../"):
            code = ("import sys, eulerdisk, eulerdisk.codegen as cg\n"
                    f"assert eulerdisk.__file__.startswith({str(src)!r}), eulerdisk.__file__\n"
                    "sys.exit(cg.main([]))\n")
            t0 = time.perf_counter()
            rc, log = _run([sys.executable, "-c", code], env, work, limits.step_s, work / "codegen.log",
                           limits.memory_gb)
            out.codegen_s = time.perf_counter() - t0
            if rc != 0:
                raise ScriptError(f"kernel generation failed (exit {rc}); see {work / 'codegen.log'}:\n{log[-2000:]}")
        out.kernels_changed = _kernel_body(generated) != before
        # the checkout's compiled kernels, for every core module the copy leaves as it is (and that
        # imports none it changed): only the rest is compiled again (tools/kernel_cache.py)
        core = src / "eulerdisk" / "core"
        _, left = kernel_cache.share(ROOT / "src" / "eulerdisk" / "core", core,
                                     kernel_cache.cache_dir(core, env["NUMBA_CACHE_DIR"]))
        out.compiled_modules = tuple(sorted(m for m in left if m not in ("__init__", "_dop853_tables")))
        # regenerated kernels: compile the rigid run's into the copy's numba cache before the tests.
        # Their first test (test_newton_euler's, a simulate) would otherwise pay that compilation
        # inside its 60 s limit (on a loaded machine it did not fit, and a timeout is no verdict);
        # the same compilation, moved. A mutant outside model/ skips it: its first test compiles only
        # the kernels its copy could not share, within the first test's longer limit
        # (MUTANT_FIRST_TEST_TIMEOUT, mutant_pytest_plugin). Whatever the mutant breaks, the tests report.
        if (mutant is None or not mutant.file.startswith("../")) and out.compiled_modules:
            code = ("import eulerdisk\n"
                    f"assert eulerdisk.__file__.startswith({str(src)!r}), eulerdisk.__file__\n"
                    "from eulerdisk.sweeps.worker import warm_up\n"
                    "warm_up()\n")
            t0 = time.perf_counter()
            rc, log = _run([sys.executable, "-c", code], env, work, limits.step_s, work / "warm_up.log",
                           limits.memory_gb)
            out.codegen_s += time.perf_counter() - t0
            if rc != 0:
                how = "timed out" if rc is None else f"exit {rc}"
                raise ScriptError(f"compiling the kernels failed ({how}); see {work / 'warm_up.log'}:\n"
                                  f"{log[-2000:]}")
        if mutant is None and out.kernels_changed:
            raise ScriptError("regenerating the unmutated model changed the kernels: run `make regen` first")
        junit = work / "junit.xml"
        cmd = [sys.executable, "-m", "pytest", "-v", "-p", "no:cacheprovider", "-p", "mutant_pytest_plugin",
               "-o", "addopts=", "--durations=20", f"--junitxml={junit}",
               *(pytest_selection(full, mutant) if only_tests is None else [_node_id(t) for t in only_tests])]
        if first_killer:
            env["MUTANT_STOP_AT_FIRST_ASSERTION"] = "1"
        if first_tests:
            (work / "first_tests.txt").write_text("\n".join(first_tests) + "\n")
            env["MUTANT_FIRST_TESTS"] = str(work / "first_tests.txt")
        t0 = time.perf_counter()
        rc, log = _run(cmd, env, work, limits.step_s, work / "pytest.log", limits.memory_gb)
        out.tests_s = time.perf_counter() - t0
        if rc is None:
            out.failed = _verbose_failures(log)
            raise ScriptError(f"tests timed out after {limits.step_s:.0f} s; see {work / 'pytest.log'}")
        if not junit.exists():
            raise ScriptError(f"pytest wrote no report (exit {rc}); see {work / 'pytest.log'}:\n{log[-2000:]}")
        out.failed, out.n_tests = _junit_failures(junit)
        stopped = first_killer and rc == 2 and "first failed assertion (tools/mutants.py" in log
        if rc not in (0, 1) and not stopped:
            raise ScriptError(f"pytest exit {rc} (collection or usage error); see {work / 'pytest.log'}:\n"
                              f"{log[-2000:]}")
    except ScriptError as e:
        out.error = str(e)
        keep = True
    except Exception as e:  # noqa: BLE001 - report, keep the directory, carry on with the others
        out.error = f"{type(e).__name__}: {e}"
        keep = True
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)
    return out


_TAG = re.compile(r" \((timeout|memory|error: [^)]*)\)$")


def _node_id(test_id: str) -> str:
    """``test_x::test_y[a]`` (the recorded form) -> ``tests/test_x.py::test_y[a]`` (pytest's)."""
    module, _, rest = _TAG.sub("", test_id).partition("::")
    return f"tests/{module}.py::{rest}"


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest() if path.is_file() else ""


def _target(m: Mutant) -> Path:
    """The file a mutant patches, relative to the checkout."""
    return Path(os.path.normpath(MODEL / m.file))


def _git(*args: str) -> str:
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def read_record(path: Path = RECORD) -> dict | None:
    """The last complete run's record, or ``None`` when there is none (or it cannot be read)."""
    try:
        rec = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return rec if isinstance(rec, dict) and isinstance(rec.get("mutants"), dict) else None


def make_record(outcomes: list[Outcome], wall_s: float, jobs: int, first_killer: bool, command: str) -> dict:
    """The record of a complete run: per mutant its verdict, killers, time and the hashes of its
    patched file and of its killers' test modules (what the bounded stage compares)."""
    mutants = {}
    for o in outcomes:
        if o.mutant is None:
            continue
        killers = [t for t in o.failed if _is_assertion(t)]
        modules = sorted({f"tests/{t.split('::')[0]}.py" for t in killers})
        mutants[o.mutant.name] = {
            "file": str(_target(o.mutant)), "file_sha256": _sha256(ROOT / _target(o.mutant)),
            "verdict": verdict(o), "seconds": round(o.codegen_s + o.tests_s, 1), "killers": killers,
            "killer_modules": {m: _sha256(ROOT / m) for m in modules},
            "compiled_modules": list(o.compiled_modules)}
    # what the copies are made of: the package, the tests and pyproject.toml (docs and tools do not count)
    dirty = bool(_git("status", "--porcelain", "--untracked-files=no", "--", "src", "tests", "pyproject.toml"))
    return {"commit": _git("rev-parse", "HEAD"), "uncommitted_changes": dirty,
            "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
            "command": command, "jobs": jobs, "first_killer": first_killer, "wall_s": round(wall_s),
            "n_mutants": len(mutants), "all_killed": all(v["verdict"] == "killed" for v in mutants.values()),
            "mutants": mutants}


def write_record(rec: dict, outcomes: list[Outcome], path: Path = RECORD, doc: Path = DOC) -> None:
    """Write the record (atomically) and its table between the markers of docs/mutants.md."""
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(rec, indent=1) + "\n")
    os.replace(tmp, path)
    text = doc.read_text()
    i, j = text.find(TABLE_BEGIN), text.find(TABLE_END)
    if i < 0 or j < i:
        raise ScriptError(f"{doc} has no record markers ({TABLE_BEGIN!r} ... {TABLE_END!r})")
    head = (f"The last complete run: {rec['n_mutants']} mutants, "
            f"{'all killed' if rec['all_killed'] else 'NOT ALL KILLED'}, on commit `{rec['commit'][:12]}`"
            f"{' with uncommitted changes in src/ or tests/' if rec['uncommitted_changes'] else ''}, {rec['date']}, "
            f"`{rec['command']}`, {rec['wall_s']} s wall ({rec['jobs']} jobs"
            f"{', first killer only' if rec['first_killer'] else ', every killer'}). "
            f"Machine-readable: `tools/mutants_record.json`.\n\n")
    table = table_markdown([o for o in outcomes if o.mutant is not None], seconds=True)
    new = text[:i + len(TABLE_BEGIN)] + "\n" + head + table + text[j:]
    tmp = doc.with_suffix(".tmp")
    tmp.write_text(new)
    os.replace(tmp, doc)


def since_record(mutants: list[Mutant], rec: dict | None, sample: int, seed: str) -> tuple[list[Mutant], dict]:
    """The bounded stage's choice: every mutant that the record does not vouch for (new, not
    killed then, its patched file or a killer's test module changed since), plus ``sample`` of the
    others drawn with the commit's hash as the seed (successive commits draw all of them in time).
    Returns the mutants and, for each, why it was chosen."""
    why: dict[str, str] = {}
    rest = []
    for m in mutants:
        r = (rec or {}).get("mutants", {}).get(m.name)
        if rec is None:
            why[m.name] = "no record of a complete run"
        elif r is None:
            why[m.name] = "new since the complete run"
        elif r.get("verdict") != "killed":
            why[m.name] = f"{r.get('verdict')} in the complete run"
        elif r.get("file_sha256") != _sha256(ROOT / _target(m)):
            why[m.name] = f"{_target(m)} changed"
        elif any(h != _sha256(ROOT / mod) for mod, h in r.get("killer_modules", {}).items()):
            changed = [mod for mod, h in r["killer_modules"].items() if h != _sha256(ROOT / mod)]
            why[m.name] = f"its killer's module {', '.join(changed)} changed"
        else:
            rest.append(m)
    rng = random.Random(int(hashlib.sha256(seed.encode()).hexdigest(), 16))
    for m in rng.sample(rest, min(sample, len(rest))):
        why[m.name] = f"sampled (seed {seed[:12]})"
    return [m for m in mutants if m.name in why], why


def _is_assertion(test_id: str) -> bool:
    """A failure of a check (an assertion), not a timeout, the memory limit or another exception."""
    return not _TAG.search(test_id)


def _grouped(test_ids: list[str], limit: int | None = None) -> str:
    """``module::test[param]`` ids as ``module: test (n cases), test; module: ...`` (``limit``:
    at most that many test functions, then ``+k more``)."""
    by_module: dict[str, dict[str, int]] = {}
    for t in test_ids:
        t = _TAG.sub("", t)
        module, _, name = t.partition("::")
        func = name.split("[", 1)[0].removeprefix("test_")
        funcs = by_module.setdefault(module.removeprefix("test_"), {})
        funcs[func] = funcs.get(func, 0) + 1
    parts, shown, total = [], 0, sum(len(f) for f in by_module.values())
    for module, funcs in by_module.items():
        names = []
        for func, n in funcs.items():
            if limit is not None and shown >= limit:
                break
            names.append(f"{func} ({n})" if n > 1 else func)
            shown += 1
        if names:
            parts.append(f"{module}: {', '.join(names)}")
    more = f"; +{total - shown} more" if shown < total else ""
    return "; ".join(parts) + more


def _other_failures(test_ids: list[str]) -> str:
    """How many failures were not assertions, by kind: ``3 timeout, 2 error: ConfigError``."""
    kinds: dict[str, int] = {}
    for t in test_ids:
        m = _TAG.search(t)
        if m:
            kinds[m.group(1)] = kinds.get(m.group(1), 0) + 1
    return ", ".join(f"{n} {k}" for k, n in kinds.items())


def verdict(o: Outcome) -> str:
    """ERROR, killed, SURVIVED, or WEAK: failures, but none of them an assertion (only timeouts, the
    memory limit or exceptions), which is not counted as a kill.  The baseline: passed or FAILED."""
    if o.error:
        return "ERROR"
    if o.mutant is None:
        return "FAILED" if o.failed else "passed"
    if any(_is_assertion(t) for t in o.failed):
        return "killed"
    return "WEAK" if o.failed else "SURVIVED"


def table_text(outcomes: list[Outcome], limit: int = 8) -> str:
    """A summary table, then for each mutant what it changes and the tests whose assertions failed."""
    rows = []
    for o in outcomes:
        asserted = [t for t in o.failed if _is_assertion(t)]
        other = _other_failures(o.failed)
        rows.append((o.label, verdict(o), f"{o.codegen_s + o.tests_s:.0f}",
                     f"{len(asserted)}/{o.n_tests}" + (f" (+ {other})" if other else ""),
                     o.error.splitlines()[0] if o.error else ", ".join(
                         dict.fromkeys(t.split("::")[0].removeprefix("test_") for t in asserted))))
    head = ("mutant", "verdict", "s", "assertions failed", "killer modules")
    widths = [max(len(r[i]) for r in [head, *rows]) for i in range(4)]
    lines = []
    for r in [head, *rows]:
        lines.append("  ".join(r[i].ljust(widths[i]) for i in range(4)) + "  " + r[4])
        if r is head:
            lines.append("  ".join("-" * w for w in widths) + "  " + "-" * 20)
    lines.append("")
    for o in outcomes:
        if o.mutant is None:
            continue
        asserted = [t for t in o.failed if _is_assertion(t)]
        lines.append(f"{o.mutant.name} ({o.mutant.file}): {o.mutant.what}")
        lines.append(f"    killed by: {_grouped(asserted, limit) or '-'}")
    return "\n".join(lines)


def table_markdown(outcomes: list[Outcome], limit: int = 12, seconds: bool = False) -> str:
    """The table for docs/mutants.md (``seconds``: with each mutant's time and what it compiled)."""
    lines = ["| mutant (file) | what it changes | killed by: failed assertions (module: test (cases)) "
             "| other failures |" + (" s | compiled |" if seconds else ""),
             "|---|---|---|---|" + ("---|---|" if seconds else "")]
    for o in outcomes:
        if o.mutant is None:
            continue
        asserted = [t for t in o.failed if _is_assertion(t)]
        killers = _grouped(asserted, limit) if asserted else f"**{verdict(o)}** {o.error}".strip()
        n = f"{len(asserted)} of {o.n_tests}: " if asserted else ""
        extra = (f" {o.codegen_s + o.tests_s:.0f} | {', '.join(o.compiled_modules) or 'nothing'} |"
                 if seconds else "")
        lines.append(f"| `{o.mutant.name}` ({o.mutant.file}) | {o.mutant.what} | {n}{killers} "
                     f"| {_other_failures(o.failed) or '-'} |{extra}")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--only", action="append", metavar="NAME", help="run only this mutant (repeatable)")
    ap.add_argument("--jobs", type=int, default=2, help="mutants run in parallel (default 2)")
    ap.add_argument("--first-killer", action="store_true",
                    help="stop each mutant's tests at its first failed assertion (faster; the table then shows one "
                         "killer)")
    ap.add_argument("--no-baseline", action="store_true", help="skip the run of the unmutated copy")
    ap.add_argument("--full", action="store_true",
                    help=f"also run {', '.join(FULL_EXTRA_MODULES + FULL_ONLY_TESTS)} (slower)")
    ap.add_argument("--record", action="store_true",
                    help=f"a complete run: write its record ({RECORD.relative_to(ROOT)}) and its table into "
                         f"{DOC.relative_to(ROOT)} (refused with --only or --since-record)")
    ap.add_argument("--since-record", action="store_true",
                    help="CI's bounded stage: the mutants the record does not vouch for (new, not killed, their "
                         "patched file or a killer's test module changed) plus --sample others drawn from the "
                         "commit's hash, the recorded killers first, and the baseline on the tests that killed")
    ap.add_argument("--sample", type=int, default=8,
                    help="with --since-record: how many of the other mutants to draw (default 8)")
    ap.add_argument("--seed", help="with --since-record: the sample's seed (default: the commit's hash)")
    ap.add_argument("--step-timeout", type=float, default=Limits.step_s,
                    help=f"wall-time limit of a mutant's codegen and of its test run [s] (default {Limits.step_s:.0f})")
    ap.add_argument("--test-timeout", type=float, default=Limits.test_s,
                    help=f"wall-time limit of one test [s] (default {Limits.test_s:.0f})")
    ap.add_argument("--memory-gb", type=float, default=Limits.memory_gb,
                    help=f"address-space limit of each subprocess [GiB] (default {Limits.memory_gb:g})")
    ap.add_argument("--keep", action="store_true", help="keep the temporary copies (always kept on an error)")
    ap.add_argument("--markdown", type=Path, help="also write the table as Markdown to this file")
    a = ap.parse_args(argv)

    modules = TEST_MODULES + (FULL_EXTRA_MODULES if a.full else ())
    limits = Limits(a.step_timeout, a.test_timeout, a.memory_gb)
    try:
        check_patches(MUTANTS)
        check_test_selection(modules)
    except ScriptError as e:
        print(f"mutants: {e}", file=sys.stderr)
        return 2
    if a.list:
        w = max(len(m.name) for m in MUTANTS)
        for m in MUTANTS:
            print(f"{m.name.ljust(w)}  {('model/' + m.file).ljust(21)}  {m.what}")
        return 0
    if a.record and (a.only or a.since_record or a.no_baseline):
        print("mutants: --record is for a complete run (every mutant and the baseline): not with --only, "
              "--since-record or --no-baseline", file=sys.stderr)
        return 2
    if a.only and a.since_record:
        print("mutants: --only and --since-record choose the mutants each: give one of them", file=sys.stderr)
        return 2
    if a.jobs < 1 or a.sample < 0:
        print("mutants: --jobs must be >= 1 and --sample >= 0", file=sys.stderr)
        return 2
    selected = list(MUTANTS)
    if a.only:
        known = {m.name: m for m in MUTANTS}
        unknown = [n for n in a.only if n not in known]
        if unknown:
            print(f"mutants: unknown mutant(s) {unknown}; see --list", file=sys.stderr)
            return 2
        selected = [known[n] for n in a.only]
    record = read_record()
    if a.since_record:
        # without git: the mutants' targets as they are (another sample whenever one of them changes)
        seed = a.seed or _git("rev-parse", "HEAD") or hashlib.sha256(
            "".join(_sha256(ROOT / _target(m)) for m in MUTANTS).encode()).hexdigest()
        selected, why = since_record(selected, record, a.sample, seed)
        if record is None:
            print(f"mutants: no readable record ({RECORD.relative_to(ROOT)}): every mutant runs", flush=True)
        else:
            print(f"mutants: the complete run of {record['date']} (commit {record['commit'][:12]}) vouches for "
                  f"{len(MUTANTS) - sum(not w.startswith('sampled') for w in why.values())} of {len(MUTANTS)}; "
                  f"running {len(selected)}:", flush=True)
        for m in selected:
            print(f"  {m.name}: {why[m.name]}", flush=True)
    # the recorded killers first: a mutant that is still killed stops at its first test
    first = {m.name: (record or {}).get("mutants", {}).get(m.name, {}).get("killers", [])[:3] for m in selected}
    # the bounded stage's baseline runs after the mutants, on the tests that killed them
    baseline_first = not (a.no_baseline or a.since_record)
    todo: list[Mutant | None] = ([None] if baseline_first else []) + selected
    lock = threading.Lock()
    t_start = time.perf_counter()

    def job(m: Mutant | None, only: list[str] | None = None) -> Outcome:
        o = run_one(m, a.full, limits, a.first_killer, a.keep, first.get(m.name) if m else None, only)
        with lock:
            extra = f" ({len(o.failed)} of {o.n_tests} tests failed)" if not o.error else f": {o.error.splitlines()[0]}"
            kept = f" [kept {o.workdir}]" if (a.keep or o.error) else ""
            compiled = ", ".join(o.compiled_modules) or "nothing"
            print(f"[{time.perf_counter() - t_start:6.0f} s] {o.label}: {verdict(o)}{extra}"
                  f" codegen and compilation {o.codegen_s:.0f} s, tests {o.tests_s:.0f} s"
                  f" (compiled: {compiled}){kept}", flush=True)
        return o

    print(f"mutants: {len(selected)} mutant(s){' + baseline' if not a.no_baseline else ''}, {a.jobs} at a time, "
          f"tests: {' '.join(m.removeprefix('tests/') for m in modules)}"
          f"{'' if a.full else ' (without ' + ', '.join(FULL_ONLY_TESTS) + ')'}", flush=True)
    pool = ThreadPoolExecutor(max_workers=a.jobs)
    try:
        outcomes = list(pool.map(job, todo))
        base = outcomes[0] if baseline_first else None
        mutant_outcomes = outcomes[1:] if baseline_first else outcomes
        if a.since_record and not a.no_baseline:
            killers = list(dict.fromkeys(t for o in mutant_outcomes for t in o.failed if _is_assertion(t)))
            if killers:
                base = job(None, killers)
    except KeyboardInterrupt:
        pool.shutdown(wait=False, cancel_futures=True)
        kill_running()
        print("mutants: interrupted; the running subprocesses were killed", file=sys.stderr)
        return 130
    pool.shutdown()
    wall = time.perf_counter() - t_start

    print()
    print(table_text(([base] if base else []) + mutant_outcomes))
    print(f"\nwall time {wall:.0f} s for {len(mutant_outcomes)} mutant(s), --jobs {a.jobs}")
    if a.markdown:
        a.markdown.write_text(table_markdown(mutant_outcomes))
        print(f"wrote {a.markdown}")
    if base is not None and (base.error or base.failed):
        print(f"\nmutants: the unmutated baseline failed ({base.error or _grouped(base.failed)}): "
              "no verdict is meaningful", file=sys.stderr)
        return 2
    errors = [o.label for o in mutant_outcomes if o.error]
    survivors = [o.label for o in mutant_outcomes if verdict(o) in ("SURVIVED", "WEAK")]
    unchanged = [o.label for o in mutant_outcomes if not o.error and not o.kernels_changed]
    if unchanged:
        print(f"note: kernels unchanged by {len(unchanged)} mutant(s) outside model/ or without a kernel change")
    if a.record and not errors:
        rec = make_record(outcomes, wall, a.jobs, a.first_killer,
                          "python tools/mutants.py " + " ".join(argv if argv is not None else sys.argv[1:]))
        write_record(rec, outcomes)
        print(f"wrote {RECORD.relative_to(ROOT)} and the table in {DOC.relative_to(ROOT)}")
    if errors:
        print(f"mutants: could not judge {errors}", file=sys.stderr)
        return 2
    if survivors:
        print(f"mutants: SURVIVED (or failed no assertion): {survivors}", file=sys.stderr)
        return 1
    print(f"all {len(mutant_outcomes)} mutants killed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
