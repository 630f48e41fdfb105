"""Frozen, validated configuration (TOML in and out).

Every field has a unit, an allowed range and a docstring in ``FIELDS``; an invalid value
raises :class:`ConfigError` naming the field and the range.  Fields each in range are still
refused together when the disk's mass, bending stiffness or ``k`` is not a positive finite
number, or when ``run.t_end / run.output_dt`` exceeds 2**53 samples.  Sections: ``disk``,
``dissipation``, ``initial``, ``run``, ``solver``, ``model``, ``contact``, ``gravity`` (SI units unless
a name says otherwise, e.g. ``_deg``).
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import tomllib
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # numpy is imported on use: `import eulerdisk` stays light
    import numpy as np


class ConfigError(ValueError):
    """A configuration problem; ``str(err)`` is one line naming the field and the allowed range."""

    def __init__(self, field_name: str, message: str):
        self.field = field_name
        # one line, whatever the offending text contains; a blank name (a TOML key "") quoted
        shown = field_name if field_name.strip() else repr(field_name)
        super().__init__(" ".join(f"{shown}: {message}".splitlines()))


class ThinPlateWarning(UserWarning):
    """The disk is too thick for the thin-plate (Kirchhoff) assumption to be comfortable."""


def _stacklevel_outside_package() -> int:
    """The ``stacklevel`` that makes a warning point at the first caller outside eulerdisk
    (and outside dataclass-generated ``__init__`` code), seen from the function calling
    :func:`warnings.warn`."""
    import sys

    package_dir = os.path.dirname(os.path.abspath(__file__))
    frame = sys._getframe(2)  # the caller of the function that warns
    level = 2
    while frame.f_back is not None:
        code = frame.f_code
        generated_init = code.co_filename == "<string>" and code.co_name == "__init__"
        if not (code.co_filename.startswith(package_dir) or generated_init):
            break
        frame = frame.f_back
        level += 1
    return level


@dataclass(frozen=True)
class Disk:
    radius: float = 0.5
    thickness: float = 0.01
    density: float = 7860.0
    youngs_modulus: float = 193e9
    poisson_ratio: float = 0.30


@dataclass(frozen=True)
class Dissipation:
    d1: float = 0.0
    d2: float = 0.0
    d3: float = 0.0
    beta: float = 0.0
    sgn: str = "exact"
    sgn_width: float = 1e-5
    model: str = "constant_moment"
    rolling_mu1: float = 0.0
    rolling_mu2: float = 0.0
    rolling_mu3: float = 0.0
    air_viscosity: float = 1.81e-5
    air_kinematic_viscosity: float = 1.50e-5
    air_boundary_layer: bool = False
    modal_damping: float | None = None


@dataclass(frozen=True)
class Initial:
    mode: str = "pseudosteady"
    theta0_deg: float = 20.0
    phi0_deg: float = 0.0
    psi0_deg: float = 0.0
    b: float = 0.0
    contact_x: float = 0.0
    contact_y: float = 0.0
    omega_axis: float = -1.5
    w1: float = 0.0
    w1_dot: float = 0.0
    gap: float = 0.0
    gap_rate: float = 0.0
    modal_start: str = "rest"


@dataclass(frozen=True)
class Run:
    t_end: float = 16.0
    theta_min_deg: float = 0.5
    mu_max: float | None = None
    output_dt: float = 5e-4
    output_precision: str = "float64"


@dataclass(frozen=True)
class Solver:
    method: str = "auto"
    rtol: float = 1e-10
    atol: float = 1e-12
    max_step: float | None = None


@dataclass(frozen=True)
class Model:
    rigid: bool = False
    rotary_inertia: bool = False
    basis: str = "paraboloid"
    modes: str = ""
    n_modes: int | None = None


@dataclass(frozen=True)
class Contact:
    model: str = "rolling"
    mu: float | None = None
    mu_kinetic: float | None = None
    restitution: float = 0.0
    friction: str = "exact"
    tanh_speed: float = 1e-4


@dataclass(frozen=True)
class Gravity:
    g: float = 9.81


SECTIONS = {
    "disk": Disk,
    "dissipation": Dissipation,
    "initial": Initial,
    "run": Run,
    "solver": Solver,
    "model": Model,
    "contact": Contact,
    "gravity": Gravity,
}

# field -> (unit, allowed range as text, check(value, cfg) -> bool, doc)
_POS = lambda v, c: v > 0  # noqa: E731
_NONNEG = lambda v, c: v >= 0  # noqa: E731
_FIN = lambda v, c: math.isfinite(v)  # noqa: E731
FIELDS: dict[str, tuple[str, str, Any, str]] = {
    "disk.radius": ("m", "> 0", _POS, "disk radius R"),
    "disk.thickness": ("m", "> 0 and < disk.radius", lambda v, c: 0 < v < c.disk.radius, "thickness c"),
    "disk.density": ("kg/m^3", "> 0", _POS, "density rho"),
    "disk.youngs_modulus": ("Pa", "> 0", _POS, "Young's modulus E"),
    "disk.poisson_ratio": ("1", "in (-1, 0.5)", lambda v, c: -1 < v < 0.5, "Poisson ratio nu"),
    "dissipation.d1": ("N m", ">= 0", _NONNEG, "dissipative moment about the line of nodes e1 (acts on theta')"),
    "dissipation.d2": ("N m", ">= 0", _NONNEG, "dissipative moment about e2 (acts on psi' sin theta)"),
    "dissipation.d3": ("N m", ">= 0", _NONNEG, "dissipative moment about the vertical e3"),
    "dissipation.beta": ("kg/s", ">= 0", _NONNEG, "structural damping of the bending mode, Q_w1 = -beta w1'"),
    "dissipation.sgn": ("", "one of tanh, algebraic, exact", lambda v, c: v in ("tanh", "algebraic", "exact"),
                        "treatment of sgn in the dissipative moment (exact: the set-valued law, each component "
                        "sticking or slipping; tanh, algebraic: smoothed over sgn_width, for comparison; "
                        "docs/dissipation.md)"),
    "dissipation.sgn_width": ("rad/s", "> 0", _POS, "regularisation width eps of sgn (tanh, algebraic)"),
    "dissipation.model": ("", "one of constant_moment, rolling_resistance, air",
                          lambda v, c: v in ("constant_moment", "rolling_resistance", "air"),
                          "extra dissipation law on top of the constant moments d_i (docs: dissipation models)"),
    "dissipation.rolling_mu1": ("m", ">= 0, and 0 unless dissipation.model = rolling_resistance",
                                lambda v, c: v >= 0 and (v == 0 or c.dissipation.model == "rolling_resistance"),
                                "rolling resistance: moment -mu1 N sgn(omega . e1) e1"),
    "dissipation.rolling_mu2": ("m", ">= 0, and 0 unless dissipation.model = rolling_resistance",
                                lambda v, c: v >= 0 and (v == 0 or c.dissipation.model == "rolling_resistance"),
                                "rolling resistance: moment -mu2 N sgn(omega . e2) e2"),
    "dissipation.rolling_mu3": ("m", ">= 0, and 0 unless dissipation.model = rolling_resistance",
                                lambda v, c: v >= 0 and (v == 0 or c.dissipation.model == "rolling_resistance"),
                                "rolling resistance: moment -mu3 N sgn(omega . e3) e3"),
    "dissipation.air_viscosity": ("Pa s", "> 0", _POS, "dynamic viscosity of the air (model air)"),
    "dissipation.air_kinematic_viscosity": ("m^2/s", "> 0", _POS,
                                            "kinematic viscosity of the air (boundary-layer option)"),
    "dissipation.air_boundary_layer": ("", "true or false", lambda v, c: True,
                                       "model air: Bildsten's (2002) boundary-layer correction"),
    "dissipation.modal_damping": ("1", ">= 0 (or absent); only with model.basis = free-plate",
                                  lambda v, c: v is None or (v >= 0 and c.model.basis == "free-plate"),
                                  "damping ratio zeta of every free-plate mode, Q_k = -2 zeta omega_k m_k q_k' "
                                  "(absent: the paraboloid's beta / (2 sqrt(K m/3)))"),
    "initial.mode": ("", "one of pseudosteady, axis", lambda v, c: v in ("pseudosteady", "axis"),
                     "pseudosteady (Sec. III.A) or rotation about the axis P-centre (Sec. III.B)"),
    "initial.theta0_deg": ("deg", "in (0, 90)", lambda v, c: 0 < v < 90, "initial inclination"),
    "initial.phi0_deg": ("deg", "finite", _FIN, "initial heading phi"),
    "initial.psi0_deg": ("deg", "finite", _FIN, "initial spin angle psi"),
    "initial.b": ("m", "> -disk.radius*cos(theta0)/6", lambda v, c: v > -c.disk.radius * math.cos(
        math.radians(c.initial.theta0_deg)) / 6, "distance from the centre to the centre of P's circle"),
    "initial.contact_x": ("m", "finite", _FIN, "x of the contact point P at t = 0"),
    "initial.contact_y": ("m", "finite", _FIN, "y of the contact point P at t = 0"),
    "initial.omega_axis": ("rad/s", "finite", _FIN, "axis mode: omega = omega_axis * e_PO"),
    "initial.w1": ("m", "finite and |w1| < disk.thickness", lambda v, c: abs(v) < c.disk.thickness,
                   "initial bending amplitude"),
    "initial.w1_dot": ("m/s", "finite", _FIN, "initial bending rate"),
    "initial.gap": ("m", ">= 0, and 0 unless contact.model = coulomb",
                    lambda v, c: v >= 0 and (v == 0 or c.contact.model == "coulomb"),
                    "height of the lowest rim point above the table at t = 0 (> 0: the disk starts in flight)"),
    "initial.gap_rate": ("m/s", "finite, 0 unless contact.model = coulomb, and >= 0 when initial.gap = 0",
                         lambda v, c: v == 0 or (c.contact.model == "coulomb" and (v > 0 or c.initial.gap > 0)),
                         "rate of the gap at t = 0 (the centre's vertical velocity added to the rolling one)"),
    "initial.modal_start": ("", "one of rest, steady; steady only with model.basis = free-plate and initial.mode "
                                "= pseudosteady",
                            lambda v, c: v == "rest" or (v == "steady" and c.model.basis == "free-plate"
                                                         and c.initial.mode == "pseudosteady"),
                            "the free-plate modes at t = 0: at rest and undeformed, or on the travelling wave of "
                            "steady rolling (analysis.linear.steady_state_modal)"),
    "run.t_end": ("s", "> 0", lambda v, c: 0 < v < math.inf, "end time"),
    "run.theta_min_deg": ("deg", "in (0, initial.theta0_deg)",
                          lambda v, c: 0 < v < c.initial.theta0_deg,
                          "the run ends when theta falls below this (theta = 0 is the finite-time singularity)"),
    "run.mu_max": ("1", "> 0 (or absent)", lambda v, c: v is None or v > 0,
                   "the run ends (status slip) when |F_t|/N exceeds this"),
    "run.output_dt": ("s", "> 0 and <= run.t_end", lambda v, c: 0 < v <= c.run.t_end, "sampling interval"),
    "run.output_precision": ("", "one of float64, float32", lambda v, c: v in ("float64", "float32"),
                             "precision of result.nc's time series: float64 lossless; float32 half the size "
                             "uncompressed, each value rounded to relative 6e-8 (t stays float64)"),
    "solver.method": ("", "one of auto, dop853, radau, quasistatic",
                      lambda v, c: v in ("auto", "dop853", "radau", "quasistatic"),
                      "integrator"),
    "solver.rtol": ("1", "in [1e-14, 1e-3]", lambda v, c: 1e-14 <= v <= 1e-3, "relative tolerance"),
    "solver.atol": ("SI", "in (0, 1e-3]", lambda v, c: 0 < v <= 1e-3, "absolute tolerance"),
    "solver.max_step": ("s", "> 0 (or absent)", lambda v, c: v is None or v > 0, "largest step"),
    "model.rigid": ("", "true or false", lambda v, c: True, "freeze w1 = 0 (rigid disk)"),
    "model.rotary_inertia": ("", "true or false", lambda v, c: True,
                             "keep the m c^2/24 |a3'|^2 term of T (docs/model.md sec. 3)"),
    "model.basis": ("", "one of paraboloid, free-plate", lambda v, c: v in ("paraboloid", "free-plate"),
                    "bending shapes: the paper's paraboloid w1, or the free circular plate's modes with the rim "
                    "free to bend (docs/modes.md)"),
    "model.modes": ("", "pairs n,s (n <= 12; not 0,0 or 1,0), e.g. \"2,0 0,1 3,0\"; only with "
                    "model.basis = free-plate", lambda v, c: _modes_ok(v, c),
                    "the free-plate modes kept, by nodal diameters n and nodal circles s"),
    "model.n_modes": ("", "an integer in [1, 30] (or absent); only with model.basis = free-plate and "
                      "without model.modes", lambda v, c: v is None or (1 <= v <= 30 and c.model.basis == "free-plate"
                                                                          and not c.model.modes),
                      "the lowest n_modes free-plate modes (absent with free-plate and no model.modes: 4, "
                      "the modes up to (1,1))"),
    "contact.model": ("", "one of rolling, coulomb", lambda v, c: v in ("rolling", "coulomb"),
                      "rolling: ideal rolling, bilateral (the paper's model); coulomb: unilateral contact with "
                      "Coulomb friction, which can slip, lift off and land (docs/contact.md)"),
    "contact.mu": ("1", ">= 0 (required when contact.model = coulomb)",
                   lambda v, c: (v is None and c.contact.model == "rolling") or (v is not None and v >= 0),
                   "static friction coefficient"),
    "contact.mu_kinetic": ("1", "in [0, contact.mu] (or absent: contact.mu)",
                           lambda v, c: v is None or (0 <= v and c.contact.mu is not None and v <= c.contact.mu),
                           "kinetic friction coefficient"),
    "contact.restitution": ("1", "in [0, 1]", lambda v, c: 0 <= v <= 1,
                            "Newton's coefficient of restitution of the normal velocity of P at an impact"),
    "contact.friction": ("", "one of exact, tanh", lambda v, c: v in ("exact", "tanh"),
                         "exact: set-valued Coulomb friction (stick and slip as events); tanh: the smooth "
                         "-mu_kinetic N tanh(|v_P|/contact.tanh_speed) v_P/|v_P| (never sticks; for comparison)"),
    "contact.tanh_speed": ("m/s", "> 0", _POS, "slip speed of the smooth friction law's tanh"),
    "gravity.g": ("m/s^2", "> 0", _POS, "gravitational acceleration"),
}

META_KEYS = ("description", "source")


def _show(value: Any, limit: int = 80) -> str:
    """``repr(value)`` for a message: bounded in length, and never raising (the repr of an
    integer of more than 4300 digits does, by default)."""
    try:
        text = repr(value)
    except ValueError:
        text = f"<an integer of {value.bit_length()} bits>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


class _TomlError(Exception):
    """TOML text that cannot be read, whatever the reason (one message)."""


def _loads(text: str) -> dict:
    """``tomllib.loads``, with every way it can fail on bad text as :class:`_TomlError`: a
    syntax error, arrays or tables nested past Python's recursion limit, an integer longer
    than Python converts (``sys.get_int_max_str_digits()``)."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise _TomlError(str(e)) from None
    except RecursionError:
        raise _TomlError("arrays or inline tables nested too deeply") from None
    except ValueError as e:  # int() refusing an integer of thousands of digits
        raise _TomlError(f"a number that cannot be read ({str(e).split(';')[0]})") from None


#: the most samples a run may ask for (``run.t_end / run.output_dt``): a double counts every
#: integer only up to 2**53, so the sample index k of the times k * output_dt is exact below it
#: (and ``t_end / output_dt`` overflowing to inf stopped the run with an OverflowError)
MAX_SAMPLES = 2**53
#: thickness/radius above which the thin-plate (Kirchhoff) assumption is strained
THIN_PLATE_RATIO = 0.1


def thin_plate_problem(cfg) -> str:
    """The one line saying the disk is too thick for the thin-plate (Kirchhoff) model, or ''.

    Parameters
    ----------
    cfg : Config

    Returns
    -------
    str
        The text of :class:`ThinPlateWarning` (and of the summary's ``model_warnings``) when
        ``disk.thickness / disk.radius > THIN_PLATE_RATIO``; '' otherwise.
    """
    ratio = cfg.disk.thickness / cfg.disk.radius
    if ratio > THIN_PLATE_RATIO:
        return (f"disk.thickness/disk.radius = {ratio:.3g} > {THIN_PLATE_RATIO:g}: the thin-plate (Kirchhoff) "
                f"assumption is strained")
    return ""


def _scale_problem(cfg: Config) -> str | None:
    """The quantities every run computes from the disk (mass, bending stiffness, ``k``) must be
    positive finite numbers: fields each in range can still overflow or underflow together
    (e.g. ``disk.radius = 1e200``: ``R**2`` overflows).  A message, or None."""
    d = cfg.disk
    R, c, rho, E, nu = d.radius, d.thickness, d.density, d.youngs_modulus, d.poisson_ratio
    mass = rho * math.pi * R * R * c
    if not 0 < mass < math.inf:
        return f"the mass rho*pi*R^2*c = {mass!r} kg; allowed: a positive finite mass"
    den = 3 * (1 - nu) * R * R
    stiffness = 2 * math.pi * E * c * c * c / den if den > 0 else math.inf
    if not 0 < stiffness < math.inf:
        return (f"the bending stiffness 2*pi*E*c^3/(3*(1-nu)*R^2) = {stiffness!r} N/m; "
                f"allowed: a positive finite stiffness")
    den = rho * c * R
    k2 = (nu * E if nu > 0 else E) / den if den > 0 else math.inf
    if not 0 < k2 < math.inf:
        return f"k^2 = {'nu*E' if nu > 0 else 'E'}/(rho*c*R) = {k2!r} 1/s^2; allowed: a positive finite k"
    return None


def parse_modes(text: str) -> list[tuple[int, int]]:
    """``model.modes``: ``"2,0 0,1 3,0"`` (or ``;``-separated) -> ``[(2, 0), (0, 1), (3, 0)]``;
    ValueError naming the offending item otherwise."""
    out: list[tuple[int, int]] = []
    for item in text.replace(";", " ").split():
        parts = item.split(",")
        if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
            raise ValueError(f"{item!r} is not a pair n,s of integers >= 0")
        n, s = int(parts[0]), int(parts[1])
        if (n, s) in ((0, 0), (1, 0)):
            raise ValueError(f"({n},{s}) is a rigid-body motion of the free plate, not an elastic mode")
        if n > 12:
            raise ValueError(f"({n},{s}): n <= 12 nodal diameters are searched")
        if (n, s) in out:
            raise ValueError(f"({n},{s}) is listed twice")
        out.append((n, s))
    return out


def _modes_ok(v: str, c) -> bool:
    """``model.modes``: '' or pairs the basis can find (``basis.parse_modes``), with free-plate."""
    if not v:
        return True
    if c.model.basis != "free-plate":
        return False
    try:
        parse_modes(v)
    except ValueError:
        return False
    return True


def _field_type(section: str, name: str) -> Any:
    for f in dataclasses.fields(SECTIONS[section]):
        if f.name == name:
            return f.type
    raise KeyError(name)


def _coerce(key: str, value: Any) -> Any:
    section, name = key.split(".")
    ftype = _field_type(section, name)
    unit, rng = FIELDS[key][0], FIELDS[key][1]
    if ftype == "bool":
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in ("true", "false"):
            return value.lower() == "true"
        raise ConfigError(key, f"{_show(value)} is not a boolean; allowed: true or false")
    if ftype == "str" and key == "model.modes" and isinstance(value, (list, tuple)):
        if not all(isinstance(v, str) for v in value):
            raise ConfigError(key, f"{_show(value)} is not a list of strings; allowed: {rng}")
        return " ".join(v.strip() for v in value)
    if ftype == "int | None":
        if value is None or (isinstance(value, str) and value.lower() in ("none", "null", "")):
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            raise ConfigError(key, f"{_show(value)} is not an integer; allowed: {rng}")
        try:
            f = float(value)
        except (ValueError, OverflowError):
            raise ConfigError(key, f"{_show(value)} is not an integer; allowed: {rng}") from None
        if not math.isfinite(f) or f != int(f):
            raise ConfigError(key, f"{_show(value)} is not an integer; allowed: {rng}")
        return int(f)
    if ftype == "str":
        if not isinstance(value, str):
            raise ConfigError(key, f"{_show(value)} is not a string; allowed: {rng}")
        return value
    # float or float | None
    if value is None:
        if "None" in ftype:
            return None
        raise ConfigError(key, f"a value is required; allowed: {rng} [{unit}]")
    if isinstance(value, bool):
        raise ConfigError(key, f"{_show(value)} is not a number; allowed: {rng} [{unit}]")
    if isinstance(value, str):
        if "None" in ftype and value.lower() in ("none", "null", ""):
            return None
        try:
            value = float(value)
        except ValueError:
            raise ConfigError(key, f"{_show(value)} is not a number; allowed: {rng} [{unit}]") from None
    if not isinstance(value, (int, float)):
        raise ConfigError(key, f"{_show(value)} is not a number; allowed: {rng} [{unit}]")
    try:
        value = float(value)
    except OverflowError:
        raise ConfigError(key, f"{_show(value)} is too large; allowed: {rng} [{unit}]") from None
    if not math.isfinite(value):
        raise ConfigError(key, f"{_show(value)} is not finite; allowed: {rng} [{unit}]")
    return value


def _names(section: str) -> list[str]:
    return sorted(f.name for f in dataclasses.fields(SECTIONS[section]))


def read_toml(path: str | Path, what: str, missing_hint: str = "") -> tuple[dict, str]:
    """Read a TOML file: ``(data, text)``; every failure is a one-line :class:`ConfigError`
    naming the file (``what`` says which kind of file, e.g. "config file")."""
    p = Path(path)
    try:
        is_dir, is_file = p.is_dir(), p.is_file()
    except OSError as e:  # e.g. a name longer than the file system allows
        raise ConfigError(str(path), f"cannot read the {what}: {e.strerror or e}") from None
    if is_dir:
        raise ConfigError(str(path), f"is a folder, not a TOML {what}")
    if not is_file:
        raise ConfigError(str(path), f"no such {what}{missing_hint}")
    try:
        text = p.read_text(encoding="utf-8")
        return _loads(text), text
    except _TomlError as e:
        raise ConfigError(str(path), f"malformed TOML: {e}") from None
    except UnicodeDecodeError:
        raise ConfigError(str(path), "not a text (UTF-8) TOML file") from None
    except OSError as e:
        raise ConfigError(str(path), f"cannot read the {what}: {e.strerror or e}") from None


def _suggest(word: str, options) -> str:
    close = difflib.get_close_matches(word, list(options), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


@dataclass(frozen=True)
class Config:
    """The complete, validated configuration of one simulation.

    Build it with :func:`load_preset`, :meth:`from_toml`, :meth:`from_dict` or the
    constructor; derive variants with :meth:`replace`.
    """

    disk: Disk = field(default_factory=Disk)
    dissipation: Dissipation = field(default_factory=Dissipation)
    initial: Initial = field(default_factory=Initial)
    run: Run = field(default_factory=Run)
    solver: Solver = field(default_factory=Solver)
    model: Model = field(default_factory=Model)
    contact: Contact = field(default_factory=Contact)
    gravity: Gravity = field(default_factory=Gravity)
    description: str = ""
    source: str = ""

    def __post_init__(self):
        self.validate()

    # ------------------------------------------------------------------ validation
    def validate(self) -> None:
        """Check every field; raise :class:`ConfigError` for the first bad one."""
        for sec, cls in SECTIONS.items():
            if not isinstance(getattr(self, sec), cls):
                raise ConfigError(sec, f"{_show(getattr(self, sec))} is not a {cls.__name__} section "
                                       f"(use Config.replace({{'{sec}.field': value}}) or a table of fields)")
        for k in META_KEYS:
            if not isinstance(getattr(self, k), str):
                raise ConfigError(k, f"{_show(getattr(self, k))} is not a string")
        for key, (unit, rng, check, _doc) in FIELDS.items():
            section, name = key.split(".")
            value = getattr(getattr(self, section), name)
            coerced = _coerce(key, value)
            if coerced != value or type(coerced) is not type(value):
                object.__setattr__(getattr(self, section), name, coerced)
                value = coerced
            if value is None and "absent" in rng:
                continue
            if not check(value, self):
                u = f" [{unit}]" if unit and unit != "1" else ""
                raise ConfigError(key, f"{_show(value)} is out of range; allowed: {rng}{u}")
        # fields each in range that are impossible together
        problem = _scale_problem(self)
        if problem:
            raise ConfigError("disk", problem)
        if self.run.mu_max is not None and self.contact.model != "rolling":
            raise ConfigError("run.mu_max", f"{self.run.mu_max!r} ends a rolling run where |F_t|/N passes it; "
                                            f"allowed: absent when contact.model = {self.contact.model} "
                                            f"(the friction limit is contact.mu)")
        samples = self.run.t_end / self.run.output_dt
        if samples > MAX_SAMPLES:
            raise ConfigError("run.output_dt", f"{self.run.output_dt!r} gives {samples:.3g} samples up to run.t_end; "
                                               f"allowed: at most 2**53 samples")
        problem = thin_plate_problem(self)
        if problem:
            warnings.warn(problem, ThinPlateWarning, stacklevel=_stacklevel_outside_package())

    # ------------------------------------------------------------------ building
    @classmethod
    def from_dict(cls, data: dict) -> Config:
        """Build from a nested dict as read from TOML; unknown keys are errors."""
        kwargs: dict[str, Any] = {}
        for sec, content in data.items():
            if sec in META_KEYS:
                if not isinstance(content, str):
                    raise ConfigError(sec, f"{_show(content)} is not a string")
                kwargs[sec] = content
                continue
            if sec not in SECTIONS:
                raise ConfigError(sec, f"unknown section{_suggest(sec, list(SECTIONS) + list(META_KEYS))}; "
                                       f"allowed: {', '.join(SECTIONS)}")
            if not isinstance(content, dict):
                raise ConfigError(sec, "must be a table of fields")
            names = {f.name for f in dataclasses.fields(SECTIONS[sec])}
            vals = {}
            for k, v in content.items():
                if k not in names:
                    raise ConfigError(f"{sec}.{k}", f"unknown field{_suggest(k, names)}; "
                                                    f"allowed: {', '.join(sorted(names))}")
                vals[k] = _coerce(f"{sec}.{k}", v)
            kwargs[sec] = SECTIONS[sec](**vals)
        return cls(**kwargs)

    @classmethod
    def from_toml(cls, path: str | Path) -> Config:
        """Read a TOML file (errors name the file and what is wrong)."""
        data, _ = read_toml(path, "config file", " (or preset name; see `eulerdisk presets`)")
        return cls.from_dict(data)

    def replace(self, changes: dict[str, Any] | None = None, **kw: Any) -> Config:
        """A copy with fields changed: ``cfg.replace({"disk.radius": 0.3})`` or
        ``cfg.replace(disk__radius=0.3)`` or ``cfg.replace(disk=Disk(...))``."""
        changes = dict(changes or {})
        for k, v in kw.items():
            changes[k.replace("__", ".")] = v
        sections = {s: getattr(self, s) for s in SECTIONS}
        meta = {k: getattr(self, k) for k in META_KEYS}
        per_section: dict[str, dict] = {}
        for key, value in changes.items():
            if key in SECTIONS:
                if isinstance(value, dict):  # a table of fields: {"disk": {"radius": 0.3}}
                    for name, v in value.items():
                        if f"{key}.{name}" not in FIELDS:
                            raise ConfigError(f"{key}.{name}", f"unknown field{_suggest(name, _names(key))}; "
                                                               f"allowed: {', '.join(_names(key))}")
                        per_section.setdefault(key, {})[name] = _coerce(f"{key}.{name}", v)
                    continue
                if not isinstance(value, SECTIONS[key]):
                    raise ConfigError(key, f"{_show(value)} is not a {SECTIONS[key].__name__} section; "
                                           f"use {key}.field=value")
                sections[key] = value
                continue
            if key in META_KEYS:
                try:
                    meta[key] = str(value)
                except ValueError:  # str() of an integer of thousands of digits
                    raise ConfigError(key, f"{_show(value)} is not a string") from None
                continue
            if "." not in key:
                raise ConfigError(key, f"unknown field{_suggest(key, FIELDS)}; use section.field")
            sec, name = key.split(".", 1)
            if sec not in SECTIONS:
                raise ConfigError(key, f"unknown section{_suggest(sec, SECTIONS)}; allowed: {', '.join(SECTIONS)}")
            if key not in FIELDS:
                raise ConfigError(key, f"unknown field{_suggest(key, FIELDS)}; "
                                       f"allowed: {', '.join(sec + '.' + n for n in _names(sec))}")
            per_section.setdefault(sec, {})[name] = _coerce(key, value)
        for sec, vals in per_section.items():
            sections[sec] = dataclasses.replace(sections[sec], **vals)
        return Config(**sections, **meta)

    def with_overrides(self, assignments: list[str]) -> Config:
        """Apply ``--set section.key=value`` strings (values parsed as TOML, else as text)."""
        changes = {}
        for a in assignments:
            if "=" not in a:
                raise ConfigError(a, "expected section.key=value")
            k, v = a.split("=", 1)
            k = k.strip()
            v = v.strip()
            try:
                val = _loads(f"x = {v}")["x"]
            except _TomlError:
                val = v
            changes[k] = val
        return self.replace(changes)

    # ------------------------------------------------------------------ output
    def to_dict(self) -> dict:
        out: dict[str, Any] = {}
        for k in META_KEYS:
            if getattr(self, k):
                out[k] = getattr(self, k)
        for sec in SECTIONS:
            d = dataclasses.asdict(getattr(self, sec))
            out[sec] = {k: v for k, v in d.items() if v is not None}
        return out

    def to_toml(self) -> str:
        """The fully resolved config as TOML (floats written with ``repr``: exact round trip)."""
        lines = []
        d = self.to_dict()
        for k in META_KEYS:
            if k in d:
                lines.append(f"{k} = {_toml_value(d[k])}")
        for sec in SECTIONS:
            lines.append("")
            lines.append(f"[{sec}]")
            for k, v in d[sec].items():
                lines.append(f"{k} = {_toml_value(v)}")
        return "\n".join(lines).lstrip("\n") + "\n"

    @property
    def mass(self) -> float:
        """``m = rho pi R^2 c`` [kg]."""
        return self.disk.density * math.pi * self.disk.radius**2 * self.disk.thickness

    @property
    def k_per_s(self) -> float:
        """The paper's stiffness parameter ``k = sqrt(nu E / (rho c R))`` [1/s] (docs/model.md sec. 7).

        For ``nu <= 0`` that formula is undefined and ``sqrt(E / (rho c R))`` is used; ``k``
        only scales the plots' time axes.
        """
        d = self.disk
        return math.sqrt(d.poisson_ratio * d.youngs_modulus / (d.density * d.thickness * d.radius)) \
            if d.poisson_ratio > 0 else math.sqrt(d.youngs_modulus / (d.density * d.thickness * d.radius))


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, int):
        return repr(v)
    return _toml_string(str(v))


_TOML_ESCAPES = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}


def _toml_string(s: str) -> str:
    """A TOML basic string: quotes, backslashes and control characters escaped."""
    out = []
    for ch in s:
        if ch in _TOML_ESCAPES:
            out.append(_TOML_ESCAPES[ch])
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


# ----------------------------------------------------------------------------------------------
# the configuration as the compiled kernels read it
# ----------------------------------------------------------------------------------------------
#: the kernels' codes of ``dissipation.sgn`` and ``dissipation.model``
SGN_MODE = {"tanh": 0, "algebraic": 1, "exact": 0}  # exact: the kernels' d1..d3 are 0 (core.stick)
DISSIPATION_MODELS = {"constant_moment": 0, "rolling_resistance": 1, "air": 2}
FRICTION_LAWS = {"exact": 0, "tanh": 1}
#: the slip speed below which sliding -> rolling is tried, the speed over which the slip direction
#: is blended with the onset's, the slip speed above which the sliding state is carried in polar
#: form, and the impact event's arming depth, relative to sqrt(g R) and R (docs/contact.md)
STICK_SPEED_REL = 1e-7
#: the exact moment law (core.stick): a slipping component sticks when ``s omega_i`` falls to
#: ``-w_stick``, ``w_stick = STICK_RATE_REL sqrt(g / R)``
STICK_RATE_REL = 1e-9
BLEND_SPEED_REL = 1e-9
POLAR_SPEED_REL = 1e-6
GAP_ARM_REL = 1e-12


def parameter_vector(cfg: Config) -> np.ndarray:
    """The kernels' parameter array: the configuration as plain floats, in the order
    ``eulerdisk.core._generated`` documents (the model's parameters, then the codes of
    ``dissipation.sgn`` and ``dissipation.model`` and the rolling-resistance and air fields).

    It lives here, with the configuration it encodes, so that ``simulation`` (which runs the
    kernels) and ``result`` (which evaluates the outputs) both read it from below them.
    """
    import numpy as np

    d, s, ct = cfg.disk, cfg.dissipation, cfg.contact
    exact = s.sgn == "exact"
    mu = ct.mu if ct.mu is not None else math.inf
    mu_k = ct.mu_kinetic if ct.mu_kinetic is not None else mu
    return np.array(
        [
            cfg.mass, d.radius, d.thickness, cfg.gravity.g, d.youngs_modulus, d.poisson_ratio, d.density,
            *((0.0, 0.0, 0.0) if exact else (s.d1, s.d2, s.d3)), s.beta, s.sgn_width,
            1.0 if cfg.model.rotary_inertia else 0.0,
            float(SGN_MODE[s.sgn]),
            float(DISSIPATION_MODELS[s.model]), s.rolling_mu1, s.rolling_mu2, s.rolling_mu3,
            s.air_viscosity, s.air_kinematic_viscosity, 1.0 if s.air_boundary_layer else 0.0,
            # the contact (core.layout): state (set per segment), mu, mu_kinetic, slip direction (per
            # segment), law, tanh speed, stick speed, gap arming depth, rigid (per run), blend speed,
            # polar layout (per segment), polar speed
            0.0, mu, mu_k, 1.0, 0.0, float(FRICTION_LAWS[ct.friction]), ct.tanh_speed,
            STICK_SPEED_REL * math.sqrt(cfg.gravity.g * d.radius), GAP_ARM_REL * d.radius,
            1.0 if cfg.model.rigid else 0.0, BLEND_SPEED_REL * math.sqrt(cfg.gravity.g * d.radius),
            0.0, POLAR_SPEED_REL * math.sqrt(cfg.gravity.g * d.radius),
            # the exact moment law (core.stick): on/off, d1..d3, the modes (per segment; 0: the
            # pointwise sign), the stick rate
            1.0 if exact else 0.0, s.d1, s.d2, s.d3, 0.0, 0.0, 0.0,
            STICK_RATE_REL * math.sqrt(cfg.gravity.g / d.radius),
        ],
        dtype=float,
    )
