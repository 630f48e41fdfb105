"""Generate the numeric kernels from the symbolic model.

``python -m eulerdisk.codegen`` derives the equations (``eulerdisk.model``) and writes
``eulerdisk/core/_generated.py``: plain-float numba functions, one per output, each a
common-subexpression-eliminated sequence of scalar assignments.  The file is committed
(numba can disk-cache functions defined in real files, not ones built by ``exec`` or
``lambdify``), and its header carries a hash of the model sources and the sympy version;
``tests/test_codegen.py`` regenerates it and checks that it is reproduced byte for byte.

``python -m eulerdisk.codegen --check`` exits 1 if the committed file is stale.
"""

from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from eulerdisk.model.equations import FREE_STATE, PARAMS, STATE, derive

HERE = Path(__file__).resolve().parent
TARGET = HERE / "core" / "_generated.py"
MODEL_SOURCES = [
    HERE / "model" / "kinematics.py",
    HERE / "model" / "energies.py",
    HERE / "model" / "equations.py",
    Path(__file__).resolve(),
]


class _KernelPrinter(PythonCodePrinter):
    """Prints ``math.`` calls and routes ``sgn`` to the kernels' sign treatment."""

    def _print_Function(self, expr):  # noqa: N802 (sympy's naming)
        if expr.func.__name__ == "sgn":
            return f"sgn_treated({self._print(expr.args[0])}, eps, sgn_mode)"
        return super()._print_Function(expr)

    def _print_Pow(self, expr, rational=False):  # noqa: N802
        b, e = expr.as_base_exp()
        if e.is_Integer and 2 <= int(e) <= 4:
            base = self.parenthesize(b, 100)
            return "*".join([base] * int(e))
        if e == -1:
            return f"1.0/{self.parenthesize(b, 100)}"
        if e.is_Integer and -4 <= int(e) <= -2:
            base = self.parenthesize(b, 100)
            return "1.0/(" + "*".join([base] * int(-e)) + ")"
        return super()._print_Pow(expr, rational=rational)


def model_hash() -> str:
    """SHA-256 over the model sources and the sympy version (first 16 hex digits)."""
    h = hashlib.sha256()
    for p in MODEL_SOURCES:
        h.update(p.read_bytes())
    h.update(sp.__version__.encode())
    return h.hexdigest()[:16]


def _function(name: str, doc: str, args: str, exprs: list, outputs: list[str], symbols_in: dict,
              returns: str | None = None) -> str:
    printer = _KernelPrinter({"fully_qualified_modules": True, "standard": "python3"})
    repl, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), optimizations="basic")
    lines = ["@numba.njit(cache=True, nogil=True, error_model=\"numpy\")", f"def {name}({args}):", f'    """{doc}"""']
    used = set()
    for e in list(reduced) + [r[1] for r in repl]:
        used |= {str(s) for s in sp.sympify(e).free_symbols}
    if any(sp.sympify(e).has(sp.Function("sgn")) for e in exprs):
        used |= {"eps", "sgn_mode"}
    for sym, code in symbols_in.items():
        if str(sym) in used:
            lines.append(f"    {sym} = {code}")
    for sym, e in repl:
        lines.append(f"    {sym} = {printer.doprint(e)}")
    for out, e in zip(outputs, reduced):
        lines.append(f"    {out} = {printer.doprint(e)}")
    if returns:
        lines.append(f"    return {returns}")
    return "\n".join(lines) + "\n"


def generate() -> str:
    """Return the source of ``core/_generated.py``."""
    eq = derive()
    state_syms = list(eq.q[:2]) + list(eq.q[3:7]) + list(eq.u)
    assert [str(s) for s in state_syms] == list(STATE)
    sym_in = {s: f"y[{i}]" for i, s in enumerate(state_syms)}
    sym_in.update({p: f"p[{i}]" for i, p in enumerate(eq.params)})
    sym_in[sp.Symbol("sgn_mode")] = f"int(p[{len(PARAMS)}])"
    sym_in_ud = dict(sym_in)
    sym_in_ud.update({s: f"ud[{i}]" for i, s in enumerate(eq.ud)})
    R = dict(zip([str(p) for p in eq.params], eq.params))["R"]
    z1 = eq.q[2]
    on_c = {z1: R * sp.sin(eq.q[4])}
    qd_of_u = list(eq.B * sp.Matrix(eq.u))
    on_v = {eq.qd[k]: qd_of_u[k] for k in range(7)}

    def c(e):
        return sp.sympify(e).subs(on_v).subs(on_c)

    parts = []
    Mr = [eq.Mr[i, j] for i in range(4) for j in range(i, 4)]
    mr_out = [f"Mr[{i}, {j}]" for i in range(4) for j in range(i, 4)]
    fr = [eq.fr[i] for i in range(4)]
    parts.append(_function(
        "reduced_system",
        "Reduced mass matrix (upper triangle) and forcing: ``Mr u' = fr`` (docs/model.md sec. 6).",
        "y, p, Mr, fr",
        Mr + fr, mr_out + [f"fr[{i}]" for i in range(4)], sym_in))
    parts.append(_function(
        "reduced_unit_moments",
        "Reduced generalised forces ``G[:, j]`` of the unit dissipative moments j = 0..3 "
        "(``model.energies.unit_moment_forces``).",
        "y, p, G",
        [eq.G[i, j] for i in range(4) for j in range(4)], [f"G[{i}, {j}]" for i in range(4) for j in range(4)],
        sym_in))
    parts.append(_function(
        "contact_force",
        "Contact force on the disk ``(lambda1, lambda2, lambda3)`` [N] from the x1, y1, z1 rows "
        "of Lagrange's equations (Newton's law), given the accelerations ``ud``.",
        "y, ud, p, out",
        [c(e) for e in eq.lam], [f"out[{i}]" for i in range(3)], sym_in_ud))
    parts.append(_function(
        "energies",
        "``(T, Vg, Ve)`` [J] on the constraint manifold (eqs. 5-7).",
        "y, p, out",
        [c(eq.T), c(eq.Vg), c(eq.Ve)], [f"out[{i}]" for i in range(3)], sym_in))
    pdiss = sum(eq.Q[k] * eq.qd[k] for k in range(7))
    parts.append(_function(
        "dissipation_power",
        "Power of the dissipative moment and structural damping, ``sum_k Q_k q_k'`` [W] (<= 0).",
        "y, p",
        [c(pdiss)], ["power"], sym_in, returns="power"))
    parts.append(_function(
        "contact_offset",
        "``rP - r1`` [m], the contact point relative to the centre (docs/model.md sec. 4).",
        "y, p, out",
        [c(e) for e in eq.contact_offset], [f"out[{i}]" for i in range(3)], sym_in))
    parts.append(_function(
        "contact_residuals",
        "Constraint residuals: height of P [m] and velocity of the material point at P [m/s], "
        "given the *stored* centre rates ``v = (x1', y1', z1')`` and height ``z1``.",
        "y, z1, v, p, out",
        [eq.holonomic] + [sp.sympify(e).subs({eq.qd[0]: sp.Symbol("vx"), eq.qd[1]: sp.Symbol("vy"),
                                             eq.qd[2]: sp.Symbol("vz")}) for e in eq.constraint_velocity],
        [f"out[{i}]" for i in range(4)],
        {**sym_in, z1: "z1", sp.Symbol("vx"): "v[0]", sp.Symbol("vy"): "v[1]", sp.Symbol("vz"): "v[2]"}))

    # the unreduced system of all seven coordinates (sliding and flight states, docs/contact.md)
    free_syms = list(eq.q) + list(eq.qd)
    assert [str(x) for x in free_syms] == list(FREE_STATE)
    sym_free = {x: f"yf[{i}]" for i, x in enumerate(free_syms)}
    sym_free.update({pp: f"p[{i}]" for i, pp in enumerate(eq.params)})
    sym_free[sp.Symbol("sgn_mode")] = f"int(p[{len(PARAMS)}])"
    M_up = [eq.M[i, j] for i in range(7) for j in range(i, 7)]
    parts.append(_function(
        "free_system",
        "Unreduced mass matrix (upper triangle) and the velocity, gravity and elastic terms: "
        "``M q'' + h = Q + C^T lambda`` over all seven coordinates, state ``yf`` = FREE_STATE.",
        "yf, p, M, h",
        M_up + list(eq.h), [f"M[{i}, {j}]" for i in range(7) for j in range(i, 7)] + [f"h[{i}]" for i in range(7)],
        sym_free))
    parts.append(_function(
        "free_moment_forces",
        "Generalised forces of the dissipative moment (eq. 11) over all seven coordinates "
        "(structural damping not included).",
        "yf, p, Q",
        list(eq.Qm), [f"Q[{i}]" for i in range(7)], sym_free))
    parts.append(_function(
        "free_unit_moments",
        "Generalised forces ``G[k, j]`` of the unit dissipative moments j = 0..3 over all seven coordinates.",
        "yf, p, G",
        [eq.Qunit[i, j] for i in range(7) for j in range(4)], [f"G[{i}, {j}]" for i in range(7) for j in range(4)],
        sym_free))
    parts.append(_function(
        "contact_jacobian",
        "Contact Jacobian ``C`` (3x7, ``vP = C q'``, the velocity of the material point at P) and "
        "``cdq = (dC/dt) q'`` (the acceleration of that point is ``C q'' + cdq``).",
        "yf, p, C, cdq",
        [eq.C[i, j] for i in range(3) for j in range(7)] + list(eq.Cdot_qd),
        [f"C[{i}, {j}]" for i in range(3) for j in range(7)] + [f"cdq[{i}]" for i in range(3)], sym_free))
    parts.append(_function(
        "free_energies",
        "``(T, Vg, Ve, gap)`` [J, J, J, m] at the unreduced state ``yf`` (eqs. 5-7; the gap is the "
        "height of the lowest rim point, ``model.kinematics.lowest_rim_height``).",
        "yf, p, out",
        [eq.T, eq.Vg, eq.Ve, eq.gap], [f"out[{i}]" for i in range(4)], sym_free))

    header = f'''"""GENERATED by ``python -m eulerdisk.codegen``: do not edit.

Numeric kernels of the deformable Euler's-disk model (docs/model.md), derived symbolically in
``eulerdisk.model`` and printed with common-subexpression elimination.

model-hash: {model_hash()}
sympy: {sp.__version__}

State ``y`` = {list(STATE)}.
Unreduced state ``yf`` = {list(FREE_STATE)}.
Parameters ``p`` = {list(PARAMS)} + [sgn_mode].
"""

# ruff: noqa
import math

import numba

from eulerdisk.core._sgn import sgn_treated

N_STATE = {len(STATE)}
N_FREE_STATE = {len(FREE_STATE)}
N_PARAMS = {len(PARAMS) + 1}
MODEL_HASH = "{model_hash()}"

'''
    return header + "\n\n".join(parts)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m eulerdisk.codegen", description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the committed kernels are stale")
    a = ap.parse_args(argv)
    src = generate()
    if a.check:
        ok = TARGET.exists() and TARGET.read_text() == src
        print("kernels up to date" if ok else "kernels stale: run python -m eulerdisk.codegen")
        return 0 if ok else 1
    tmp = TARGET.with_suffix(".tmp")
    tmp.write_text(src)
    tmp.replace(TARGET)
    print(f"wrote {TARGET} (model-hash {model_hash()})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
