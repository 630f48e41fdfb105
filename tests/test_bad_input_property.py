"""Bad input, by property (issue 13): whatever a user types, no traceback.

Hypothesis feeds random TOML values and types to every field of ``config.FIELDS`` (strings,
floats with nan/inf/negative/huge, integers past 64 bits, booleans, dates, arrays, tables),
drops fields and sections, adds unknown keys and sections, corrupts the TOML text, and builds
random command lines (subcommands, options, ``--set`` strings, paths that do not exist, that
are folders, that are too long).  The properties:

* the configuration layer returns a valid :class:`Config` or raises :class:`ConfigError`
  whose message is one line; nothing else escapes;
* a config it accepts obeys the documented ranges (an independent table below, written from
  the README and the field docs, not from the checks in ``config.py``), and one it rejects had
  something wrong with it (an untouched preset is always accepted);
* ``eulerdisk.cli.main`` exits 0 or 2 (argparse's own errors included), never with a
  traceback, and for 2 prints exactly one error line on stderr (besides any one-line
  ``eulerdisk: warning:`` lines about the config it read); exit 1 is documented only for a
  solver failure, which cannot happen here because no integration step is ever taken.

Runs stay cheap: the compiled step loops (``integrate_chunk``, ``radau_chunk``), the paper
reproduction and the sweep runner are replaced by stubs that raise :class:`_Launched`, so an
accepted command line gets through every check that precedes the first step (parameter
vector, initial state, initial contact force, method choice, output folder, sample buffers)
and stops there.  ``equations`` is only given bad options (its sympy derivation takes ~20 s).

The Hypothesis settings are fixed for CI: derandomised, no example database, the failing
example printed as a reproducible blob.  ``EULERDISK_FUZZ=N`` multiplies the example counts
and draws fresh random examples (a local deep run); unset, every run is the same.
"""

from __future__ import annotations

import contextlib
import dataclasses
import datetime as dt
import functools
import io
import math
import os
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, reject, settings
from hypothesis import strategies as st

import eulerdisk
from eulerdisk import config as config_mod
from eulerdisk._presets import load_preset, preset_names
from eulerdisk.cli import main
from eulerdisk.config import FIELDS, META_KEYS, SECTIONS, Config, ConfigError

_FUZZ = int(os.environ.get("EULERDISK_FUZZ", "0") or 0)


def _settings(n: int) -> settings:
    """CI: ``n`` derandomised examples, no database; ``EULERDISK_FUZZ=k``: ``k n`` random ones."""
    return settings(
        max_examples=n * max(_FUZZ, 1),
        derandomize=not _FUZZ,
        database=None,
        print_blob=True,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                               HealthCheck.data_too_large, HealthCheck.filter_too_much],
    )


PRESETS = tuple(preset_names())


@functools.cache
def _preset(name: str) -> Config:
    """A preset, loaded once (the toy and the quarter warn that they are thick: not news here)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", config_mod.ThinPlateWarning)
        return load_preset(name)


LONG_NAME = "x" * 300  # longer than NAME_MAX (255): stat() fails with ENAMETOOLONG, not ENOENT


# ---------------------------------------------------------------------------------------------
# an independent statement of what a valid config is (from the README's field table): necessary
# conditions, one field at a time, and four of the cross-field rules in _assert_valid
def _finite(v):
    return math.isfinite(v)


def _pos(v):
    return v > 0


def _nonneg(v):
    return v >= 0


def _one_of(*names):
    return lambda v: v in names


EXPECT = {
    "disk.radius": _pos,
    "disk.thickness": _pos,
    "disk.density": _pos,
    "disk.youngs_modulus": _pos,
    "disk.poisson_ratio": lambda v: -1 < v < 0.5,
    "dissipation.d1": _nonneg,
    "dissipation.d2": _nonneg,
    "dissipation.d3": _nonneg,
    "dissipation.beta": _nonneg,
    "dissipation.sgn": _one_of("tanh", "algebraic", "exact"),
    "dissipation.sgn_width": _pos,
    "dissipation.model": _one_of("constant_moment", "rolling_resistance", "air"),
    "dissipation.rolling_mu1": _nonneg,
    "dissipation.rolling_mu2": _nonneg,
    "dissipation.rolling_mu3": _nonneg,
    "dissipation.air_viscosity": _pos,
    "dissipation.air_kinematic_viscosity": _pos,
    "dissipation.air_boundary_layer": lambda v: v in (True, False),
    "initial.mode": _one_of("pseudosteady", "axis"),
    "initial.modal_start": _one_of("rest", "steady"),
    "initial.theta0_deg": lambda v: 0 < v < 90,
    "initial.phi0_deg": _finite,
    "initial.psi0_deg": _finite,
    "initial.b": _finite,
    "initial.contact_x": _finite,
    "initial.contact_y": _finite,
    "initial.omega_axis": _finite,
    "initial.w1": _finite,
    "initial.w1_dot": _finite,
    "initial.gap": _nonneg,
    "initial.gap_rate": _finite,
    "run.t_end": _pos,
    "run.theta_min_deg": lambda v: 0 < v < 90,
    "run.mu_max": lambda v: v is None or v > 0,
    "run.output_dt": _pos,
    "run.output_precision": _one_of("float64", "float32"),
    "solver.method": _one_of("auto", "dop853", "radau", "quasistatic"),
    "solver.rtol": lambda v: 1e-14 <= v <= 1e-3,
    "solver.atol": lambda v: 0 < v <= 1e-3,
    "solver.max_step": lambda v: v is None or v > 0,
    "model.rigid": lambda v: v in (True, False),
    "model.rotary_inertia": lambda v: v in (True, False),
    "model.basis": _one_of("paraboloid", "free-plate"),
    "model.modes": lambda v: isinstance(v, str),
    "model.n_modes": lambda v: v is None or 1 <= v <= 30,
    "dissipation.modal_damping": lambda v: v is None or v >= 0,
    "contact.model": _one_of("rolling", "coulomb"),
    "contact.mu": lambda v: v is None or v >= 0,
    "contact.mu_kinetic": lambda v: v is None or v >= 0,
    "contact.restitution": lambda v: 0 <= v <= 1,
    "contact.friction": _one_of("exact", "tanh"),
    "contact.tanh_speed": _pos,
    "gravity.g": _pos,
}


def test_expect_covers_every_field():
    """A new field needs its line in EXPECT (and so is fuzzed with an oracle)."""
    assert set(EXPECT) == set(FIELDS)


def _kind(key: str) -> str:
    """float, optfloat, bool or str: the declared type of the field (dataclass annotation)."""
    sec, name = key.split(".")
    ftype = next(f.type for f in dataclasses.fields(SECTIONS[sec]) if f.name == name)
    return {"bool": "bool", "str": "str", "float": "float", "int | None": "optint"}.get(ftype, "optfloat")


def _type_ok(key: str, v) -> bool:
    """Could a value of this type be accepted for ``key`` at all (booleans and numbers may be
    given as strings; a number must be finite)?"""
    kind = _kind(key)
    if v is None:
        return kind in ("optfloat", "optint")  # absent
    if kind == "bool":
        return isinstance(v, bool) or (isinstance(v, str) and v.lower() in ("true", "false"))
    if kind == "str":
        # model.modes is also given as a list of "n,s" strings (the issue's ["2,0", "0,1"])
        return isinstance(v, str) or (key == "model.modes" and isinstance(v, (list, tuple))
                                      and all(isinstance(x, str) for x in v))
    if kind == "optint":
        if isinstance(v, bool):
            return False
        if isinstance(v, str):
            if v.lower() in ("", "none", "null"):
                return True
            try:
                v = float(v)
            except ValueError:
                return False
        if not isinstance(v, (int, float)):
            return False
        try:
            f = float(v)
        except OverflowError:
            return False
        return math.isfinite(f) and f == int(f)
    if isinstance(v, bool):
        return False
    if isinstance(v, str):
        if kind == "optfloat" and v.lower() in ("", "none", "null"):
            return True
        try:
            v = float(v)
        except ValueError:
            return False
    if not isinstance(v, (int, float)):
        return False
    try:
        return math.isfinite(float(v))
    except OverflowError:
        return False


def _assert_valid(cfg: Config) -> None:
    """Every field of an accepted config has its declared type and a documented value."""
    assert isinstance(cfg, Config)
    for key, ok in EXPECT.items():
        sec, name = key.split(".")
        v = getattr(getattr(cfg, sec), name)
        kind = _kind(key)
        if kind in ("float", "optfloat"):
            assert v is None and kind == "optfloat" or type(v) is float and math.isfinite(v), (key, v)
        elif kind == "optint":
            assert v is None or type(v) is int, (key, v)
        elif kind == "bool":
            assert type(v) is bool, (key, v)
        else:
            assert type(v) is str, (key, v)
        assert ok(v), f"accepted {key} = {v!r}, outside its documented range"
    assert cfg.disk.thickness < cfg.disk.radius
    assert 0 < cfg.run.output_dt <= cfg.run.t_end
    assert cfg.run.theta_min_deg < cfg.initial.theta0_deg
    assert abs(cfg.initial.w1) < cfg.disk.thickness


def _assert_one_line(err: ConfigError) -> None:
    msg = str(err)
    assert msg and len(msg.splitlines()) == 1 and "\n" not in msg, repr(msg)
    assert isinstance(err.field, str) and msg.split(": ")[0].strip(), f"the message names no field: {msg!r}"


# ---------------------------------------------------------------------------------------------
# strategies: values of every type TOML can hold (and a few only Python can)
_TEXT = st.text(st.characters(exclude_categories=("Cs",)), max_size=12)
_SPECIAL_FLOATS = st.sampled_from([
    0.0, -0.0, -1.0, 1.0, 0.5, 90.0, 1e-300, 5e-324, -5e-324, 1e-14, 1e-3, 1e300, -1e300,
    1.7976931348623157e308, math.nan, -math.nan, math.inf, -math.inf,
])
_FLOATS = st.floats() | _SPECIAL_FLOATS
_INTS = st.integers(-2**63, 2**63 - 1) | st.sampled_from([0, 1, -1, 2**63 - 1, -2**63])
_SPECIAL_TEXT = st.sampled_from([
    "", " ", "nan", "NaN", "inf", "-inf", "+inf", "1e999", "-1e999", "1e-999", "0", "-0", "1_000", "0x10", "1e3",
    "true", "false", "True", "FALSE", "yes", "None", "none", "null", "tanh", "algebraic", "constant_moment",
    "rolling_resistance", "air", "pseudosteady", "axis", "auto", "dop853", "radau", "quasistatic", "\n", "a\nb",
    "\u2028", "\x85", "\x0b", "\x7f", "\u0663", "1" * 400, "é", "💥",
])
_STRINGS = _TEXT | _SPECIAL_TEXT
_DATES = st.dates() | st.datetimes() | st.times()
_SCALARS = _FLOATS | _INTS | _STRINGS | st.booleans() | _DATES
TOML_VALUES = st.recursive(
    _SCALARS,
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(_STRINGS, inner, max_size=3),
    max_leaves=5,
)
# Python-only values for Config.replace / from_dict (no TOML spelling)
PY_VALUES = TOML_VALUES | st.sampled_from([None, 10**400, -10**400, 1j, b"1", object(), (1.0,), {1.0}])


def _near(value):
    """Values close to a field's preset value: the edges of its range are where checks go wrong."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return st.just(value)
    return st.sampled_from([-1.0, 0.0, 1e-12, 0.5, 0.999999, 1.000001, 2.0, 1e6, 1e300]).map(lambda f: value * f)


def field_value(key: str, base: Config | None = None):
    """Any value for ``key``: any type, or near the base config's value, or one of its choices."""
    kind = _kind(key)
    options = [TOML_VALUES]
    if base is not None:
        sec, name = key.split(".")
        options.append(_near(getattr(getattr(base, sec), name)))
    if kind in ("float", "optfloat"):
        options.append(_FLOATS)
    if kind == "optint":
        options.append(_INTS | st.sampled_from([1, 4, 30, 31, 0, -1, 2.0, 2.5]))
    if kind == "str":
        options.append(_SPECIAL_TEXT)
    if kind == "bool":
        options.append(st.sampled_from([True, False, "true", "False", 1, 0, "yes"]))
    return st.one_of(*options)


# ---------------------------------------------------------------------------------------------
# an independent TOML writer (the one in config.py is under test elsewhere)
def _tq(s: str) -> str:
    """A TOML basic string (also used for every key: quoted keys are always valid)."""
    out = []
    for ch in s:
        o = ord(ch)
        if ch in '"\\':
            out.append("\\" + ch)
        elif 0x20 <= o < 0x7F:
            out.append(ch)
        elif o <= 0xFFFF:
            out.append(f"\\u{o:04X}")
        else:
            out.append(f"\\U{o:08X}")
    return '"' + "".join(out) + '"'


def _tv(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)  # nan, inf, -inf, 1e+300 are TOML floats
    if isinstance(v, str):
        return _tq(v)
    if isinstance(v, (dt.datetime, dt.date, dt.time)):
        return v.isoformat()
    if isinstance(v, list):
        return "[" + ", ".join(_tv(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_tq(k)} = {_tv(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def _set_text(v) -> str:
    """The text of ``--set key=<text>`` for a value (None: the optional field left absent)."""
    return "none" if v is None else _tv(v)


def toml_document(data: dict) -> str:
    """``data`` as TOML; a None (an optional field left absent) is not written."""
    lines = [f"{_tq(k)} = {_tv(v)}" for k, v in data.items() if not isinstance(v, dict) and v is not None]
    for k, v in data.items():
        if isinstance(v, dict):
            lines.append(f"[{_tq(k)}]")
            lines += [f"{_tq(n)} = {_tv(x)}" for n, x in v.items() if x is not None]
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------------
# whole documents: a preset, then a few mutations
def _table(data: dict, sec: str) -> dict:
    """``data[sec]`` as a table (replacing a non-table put there by an earlier mutation)."""
    if not isinstance(data.get(sec), dict):
        data[sec] = {}
    return data[sec]


@st.composite
def config_documents(draw):
    """``(data, mutated)``: a preset's dict with random mutations; ``mutated`` False: untouched."""
    base = _preset(draw(st.sampled_from(PRESETS)))
    data = base.to_dict()
    n = draw(st.integers(0, 4))
    for _ in range(n):
        what = draw(st.sampled_from(["set", "set", "set", "drop_field", "drop_section", "unknown_key",
                                     "unknown_section", "not_a_table", "meta"]))
        if what == "set":
            key = draw(st.sampled_from(sorted(FIELDS)))
            sec, name = key.split(".")
            _table(data, sec)[name] = draw(field_value(key, base))
        elif what == "drop_field":
            key = draw(st.sampled_from(sorted(FIELDS)))
            sec, name = key.split(".")
            if isinstance(data.get(sec), dict):
                data[sec].pop(name, None)
        elif what == "drop_section":
            data.pop(draw(st.sampled_from(sorted(SECTIONS))), None)
        elif what == "unknown_key":
            sec = draw(st.sampled_from(sorted(SECTIONS)))
            name = draw(_STRINGS | st.sampled_from(["radius ", "Radius", "t_End", "d4", "mu_max_"]))
            _table(data, sec)[name] = draw(TOML_VALUES)
        elif what == "unknown_section":
            sec = draw(_STRINGS | st.sampled_from(["disks", "Disk", "solvers", "sweep", "base"]))
            data[sec] = draw(st.dictionaries(_STRINGS, TOML_VALUES, max_size=2) | TOML_VALUES)
        elif what == "not_a_table":
            data[draw(st.sampled_from(sorted(SECTIONS)))] = draw(_SCALARS | st.lists(_SCALARS, max_size=2))
        else:
            data[draw(st.sampled_from(META_KEYS))] = draw(TOML_VALUES)
    return data, n > 0


def _clearly_bad(data: dict) -> str | None:
    """A reason any validator must refuse ``data`` (structure or type), or None."""
    for sec, content in data.items():
        if sec in META_KEYS:
            if not isinstance(content, str):
                return f"{sec} is not a string"
            continue
        if sec not in SECTIONS:
            return f"unknown section {sec!r}"
        if not isinstance(content, dict):
            return f"{sec} is not a table"
        for name, v in content.items():
            key = f"{sec}.{name}"
            if key not in FIELDS:
                return f"unknown field {key!r}"
            if not _type_ok(key, v):
                return f"{key} = {v!r} has the wrong type or is not finite"
    return None


def _from_document(text: str | bytes, tmp: Path):
    p = tmp / "case.toml"
    if isinstance(text, bytes):
        p.write_bytes(text)
    else:
        p.write_text(text, encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", config_mod.ThinPlateWarning)
        try:
            return Config.from_toml(p)
        except ConfigError as err:
            _assert_one_line(err)
            return err


def _prerun_checks(cfg: Config) -> None:
    """What ``simulate`` checks before its first step: only ConfigError may come out."""
    from eulerdisk import simulation

    try:
        p = simulation.parameter_vector(cfg)
        y0 = simulation.initial_state(cfg)
        simulation.check_initial_contact(cfg, y0, p)
        simulation.choose_method(cfg)
    except ConfigError as err:
        _assert_one_line(err)


@given(doc=config_documents())
@_settings(250)
def test_config_documents(doc, tmp_path):
    """A preset with fields set to anything, fields and sections dropped, unknown keys and
    sections added: from_toml accepts it (and then it is valid) or refuses it in one line."""
    data, mutated = doc
    got = _from_document(toml_document(data), tmp_path)
    reason = _clearly_bad(data)
    event("refused" if isinstance(got, ConfigError) else "accepted")
    if isinstance(got, ConfigError):
        assert mutated, f"an untouched preset was refused: {got}"
        return
    assert reason is None, f"accepted although {reason}"
    _assert_valid(got)
    _prerun_checks(got)


@pytest.mark.parametrize("key", sorted(FIELDS))
@given(data=st.data())
@_settings(25)
def test_every_field_any_value(key, data, tmp_path):
    """Each field of FIELDS, one at a time, set to a random value of a random type, three ways:
    in a TOML file, through Config.replace (Python values too) and as a --set string."""
    base = _preset(data.draw(st.sampled_from(PRESETS), label="preset"))
    sec, name = key.split(".")
    value = data.draw(field_value(key, base), label="value")
    d = base.to_dict()
    d.setdefault(sec, {})[name] = value
    got = _from_document(toml_document(d), tmp_path)
    if not isinstance(got, ConfigError):
        assert _type_ok(key, value), f"accepted {key} = {value!r}"
        _assert_valid(got)

    pyvalue = data.draw(st.one_of(PY_VALUES, st.just(value)), label="python value")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", config_mod.ThinPlateWarning)
        try:
            cfg = base.replace({key: pyvalue})
        except ConfigError as err:
            _assert_one_line(err)
        else:
            assert _type_ok(key, pyvalue), f"accepted {key} = {pyvalue!r}"
            _assert_valid(cfg)

        text = data.draw(st.one_of(st.just(_set_text(value)), _STRINGS), label="--set text")
        try:
            cfg = base.with_overrides([f"{key}={text}"])
        except ConfigError as err:
            _assert_one_line(err)
        else:
            _assert_valid(cfg)


def _mangle(text: str, draw) -> str:
    """Corrupt TOML text: cut, insert, duplicate a line, or truncate."""
    how = draw(st.sampled_from(["cut", "insert", "dup", "truncate", "replace"]))
    i = draw(st.integers(0, len(text)))
    if how == "cut":
        return text[:i] + text[i + draw(st.integers(1, 20)):]
    if how == "insert":
        return text[:i] + draw(st.sampled_from(["[", "]", "=", '"', "'", "{", "\n[disk]\n", "\\", "#", "\x00",
                                                "= =", "\n\n[[disk]]\n", "\ufeff"]) | _TEXT) + text[i:]
    if how == "dup" and text.strip():
        lines = text.splitlines()
        j = draw(st.integers(0, len(lines) - 1))
        return "\n".join(lines[: j + 1] + [lines[j]] + lines[j + 1:])
    if how == "truncate":
        return text[:i]
    return draw(_TEXT)


PATHOLOGICAL = [
    "radius = " + "[" * 5000,  # nesting deeper than Python's recursion limit
    "[disk]\nradius = " + "[" * 5000 + "]" * 5000,
    "[disk]\nradius = " + "{a = " * 3000,
    "[disk]\nradius = " + "1" * 5000,  # more digits than int() converts by default
    "[disk]\nradius = -" + "9" * 4301,
    "[disk]\nradius = 0x" + "f" * 5000,  # a huge (but parseable) integer
    "[disk]\nradius = 1e99999",
    "[disk]\nradius = nan",
    "[disk]\nradius = 1979-05-27T07:32:00Z",
    "[disk]\nradius = 0.3\nradius = 0.4",
    "[[disk]]\nradius = 0.3",
    "disk = 3",
    "[disk.radius]\nx = 1",
    "\ufeff[disk]\nradius = 0.3",
    "[disk]\nradius = 0.3\x00",
]


@given(data=st.data())
@_settings(150)
def test_malformed_toml_text(data, tmp_path):
    """Corrupted preset text, random text, invalid UTF-8: one-line ConfigError or a valid Config."""
    base = data.draw(st.sampled_from(PRESETS))
    text = _preset(base).to_toml()
    kind = data.draw(st.sampled_from(["mangle", "mangle", "random", "bytes", "pathological"]))
    if kind == "mangle":
        doc = text
        for _ in range(data.draw(st.integers(1, 3))):
            doc = _mangle(doc, data.draw)
    elif kind == "random":
        doc = data.draw(st.text(st.characters(exclude_categories=("Cs",)), max_size=200))
    elif kind == "bytes":
        doc = data.draw(st.binary(max_size=100)) + b"\xff\xfe" + text.encode()
    else:
        doc = data.draw(st.sampled_from(PATHOLOGICAL))
    got = _from_document(doc, tmp_path)
    if not isinstance(got, ConfigError):
        _assert_valid(got)


@pytest.mark.parametrize("doc", PATHOLOGICAL, ids=range(len(PATHOLOGICAL)))
def test_pathological_toml_every_one(doc, tmp_path):
    """Each pathological text, not left to chance: a one-line ConfigError."""
    got = _from_document(doc, tmp_path)
    assert isinstance(got, ConfigError), got


# ---------------------------------------------------------------------------------------------
# the command line, in process
class _Launched(Exception):
    """Raised by the stubs where real work (integration, reproduction, a sweep) would start."""


def _stub(*args, **kwargs):
    raise _Launched()


@pytest.fixture
def no_long_work(monkeypatch):
    """Stop every accepted command where it would start to integrate (or to run the paper's
    cases, or a sweep): everything before the first step is real."""
    from eulerdisk import sweeps
    from eulerdisk.analysis import report
    from eulerdisk.core import integrate, radau

    monkeypatch.setattr(integrate, "integrate_chunk", _stub)
    monkeypatch.setattr(radau, "radau_chunk", _stub)
    monkeypatch.setattr(report, "reproduce", _stub)
    monkeypatch.setattr(sweeps, "run_sweep", _stub)


def _call(argv):
    """``main(argv)`` in process: ``(status, stdout, stderr, escaped warnings)``; status is the
    return value, argparse's exit code, or "launched"."""
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(record=True) as caught, contextlib.redirect_stdout(out), \
            contextlib.redirect_stderr(err):
        warnings.simplefilter("always")
        try:
            rc = main(argv)
        except SystemExit as e:  # argparse: --help, --version, usage errors
            rc = e.code
        except _Launched:
            rc = "launched"
    # the categories a real process does not print by default (ResourceWarning: also whenever GC runs)
    hidden = (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning)
    escaped = [w for w in caught if not issubclass(w.category, hidden)]
    return rc, out.getvalue(), err.getvalue(), escaped


def _check_outcome(argv, rc, out, err, escaped):
    where = f"argv={argv!r}\nexit {rc!r}\nstderr={err!r}"
    assert "Traceback" not in err, where
    assert rc in (0, 2, "launched"), where
    lines = err.splitlines()
    errors = [ln for ln in lines if not ln.startswith("eulerdisk: warning: ")]
    if rc == 2:
        assert len(errors) == 1, "exit 2 needs exactly one error line on stderr\n" + where
        assert errors[0].startswith("eulerdisk") and "error" in errors[0], where
    else:
        assert errors == [], where
    # a warning escaping main would print two lines (file:line, source) in a real process
    assert not escaped, f"{where}\nwarnings escaped: {[str(w.message) for w in escaped]}"


def _workspace(tmp: Path, draw) -> None:
    """Files the command lines may name: a malformed TOML, a random config, a random sweep,
    a folder, a text file, a result.nc that is not NetCDF."""
    (tmp / "bad.toml").write_text("[disk\nradius = ")
    data, _ = draw(config_documents(), label="cfg.toml")
    (tmp / "cfg.toml").write_text(toml_document(data))
    base = draw(st.sampled_from(PRESETS), label="sweep base")
    key = draw(st.sampled_from(sorted(FIELDS)), label="swept field")
    values = draw(st.lists(field_value(key, _preset(base)).filter(lambda v: v is not None), min_size=1, max_size=3),
                  label="swept values")
    sweep = {"base": base, "set": {"run.t_end": 1e-3, "run.output_dt": 5e-4},
             "grid": {key: values}, "output": {"dt": 5e-4}}
    (tmp / "sweep.toml").write_text(toml_document(sweep))
    (tmp / "a_dir").mkdir()
    (tmp / "a_dir" / "something").write_text("x")
    (tmp / "notes.txt").write_text("not a config\n")
    (tmp / "result.nc").write_text("not NetCDF")


_ARG_TEXT = st.text(st.characters(exclude_categories=("Cs",), exclude_characters="\x00"), max_size=12)
# paths stay inside the example's folder (reproduce --force removes DIR/figures and DIR/runs)
_REL_TEXT = _ARG_TEXT.filter(lambda s: not s.startswith(("/", "~")) and ".." not in s)
_PATHS = st.sampled_from([
    "bad.toml", "cfg.toml", "sweep.toml", "a_dir", "notes.txt", "result.nc", "missing.toml", "no/such/dir/x.toml",
    ".", "", "-", "out", "out/x", "a_dir/something/below", LONG_NAME, f"{LONG_NAME}.toml", "cfg.toml/x",
]) | _REL_TEXT
_NUMBERS = st.sampled_from(["0", "-1", "1e-3", "nan", "inf", "-inf", "1e999", "20", "abc", "", " 1", "1e-300"])
_JUNK = _ARG_TEXT | st.sampled_from(["-", "--", "-x", "--bogus", "--set", "--out=", "-h", "--help", "--version",
                                     "--set=disk.radius=0.3", "--qui", "--no-fig", "a\nb", "é"])


def _set_strings():
    key = st.sampled_from(sorted(FIELDS)) | st.sampled_from([*SECTIONS, *META_KEYS, "", "disk.", ".radius", "x.y.z"]) \
        | _ARG_TEXT
    val = st.one_of(TOML_VALUES.map(_tv), _ARG_TEXT, _NUMBERS, st.sampled_from(["[" * 3000, "1" * 5000, "{radius=1}"]))
    return st.one_of(st.tuples(key, val).map(lambda kv: f"{kv[0]}={kv[1]}"), _ARG_TEXT)


SUBCOMMANDS = ("run", "presets", "equations", "reproduce", "sound", "animate", "sweep", "sweep-plot")


@st.composite
def command_lines(draw):
    sub = draw(st.sampled_from([*SUBCOMMANDS, "run", "run", "sweep", "", "junk", "--version", "--help"]))
    opts: list[list[str]] = []

    def some(*choices):
        for _ in range(draw(st.integers(0, 4))):
            opts.append(draw(st.one_of(*choices)))

    flag = lambda *names: st.sampled_from([[n] for n in names])  # noqa: E731
    opt = lambda name, values: values.map(lambda v: [name, v])  # noqa: E731
    junk = _JUNK.map(lambda j: [j])
    if sub == "run":
        head = ["run", draw(st.sampled_from(PRESETS) | _PATHS)]
        some(opt("--set", _set_strings()), opt("--set", _set_strings()), opt("--out", _PATHS),
             flag("--force", "--no-figures", "--quiet"), junk)
    elif sub == "presets":
        head = ["presets"]
        if draw(st.booleans()):
            opts.append(draw(junk))
    elif sub == "equations":  # always with a bad option or --help: the real derivation takes ~20 s
        head = ["equations", *draw(st.sampled_from([[], ["--latex"]]))]
        bad = st.sampled_from(["--bogus", "extra", "-x", "--latex=1", "--help", "-h", "a\nb", "--", "-"])
        opts.append([draw(bad), draw(_ARG_TEXT.map(lambda t: "x" + t))])  # a stray positional: always an error
    elif sub == "reproduce":
        head = ["reproduce"]
        some(opt("--out", _PATHS), flag("--force", "--quick", "--quiet"), junk)
    elif sub in ("sound", "animate"):
        head = [sub, draw(_PATHS)]
        some(opt("--out", _PATHS), opt("--speed", _NUMBERS), opt("--start", _NUMBERS), opt("--end", _NUMBERS),
             opt("--signal", st.sampled_from(["w1", "normal_force", "theta"])), opt("--level", _NUMBERS),
             opt("--exaggerate", _NUMBERS), opt("--fps", _NUMBERS), flag("--quiet"), junk)
    elif sub == "sweep":
        head = ["sweep", draw(_PATHS)]
        some(opt("--out", _PATHS), opt("--workers", _NUMBERS), opt("--scheduler", _ARG_TEXT),
             flag("--resume", "--force", "--dry-run", "--dry-run", "--quiet"), junk)
    elif sub == "sweep-plot":
        fieldname = st.sampled_from(sorted(FIELDS)) | _ARG_TEXT
        head = ["sweep-plot", draw(_PATHS)]
        some(opt("--x", fieldname), opt("--y", fieldname), opt("--color", st.sampled_from(["t_final_s", "status"])),
             opt("--where", _set_strings()), opt("--out", _PATHS), flag("--logx", "--logy", "--logcolor"), junk)
    elif sub == "junk":
        head = [draw(_JUNK)]
        some(junk)
    elif sub == "":
        head = []
    else:
        head = [sub]
    order = draw(st.permutations(range(len(opts)))) if opts else []
    argv = head + [tok for i in order for tok in opts[i]]
    if draw(st.integers(0, 9)) == 0 and argv:  # now and then, a stray token anywhere
        argv.insert(draw(st.integers(0, len(argv))), draw(_JUNK))
    return argv


# Bugs of the command-line layer found by these properties, now fixed (each keeps its
# reproducer below as a regression test). An entry here would make the property tests skip
# (reject) examples with exactly that outcome while a bug waits for its fix.
KNOWN_CLI_BUGS: dict = {}


def _known_bug(rc, err) -> str | None:
    return next((name for name, sig in KNOWN_CLI_BUGS.items() if sig(rc, err)), None)


@given(data=st.data())
@_settings(300)
def test_command_line(data, no_long_work):
    """Random command lines: exit 0 or 2 (one error line), or stopped where the work starts."""
    with tempfile.TemporaryDirectory() as tmp, contextlib.chdir(tmp):
        _workspace(Path(tmp), data.draw)
        argv = data.draw(command_lines(), label="argv")
        rc, out, err, escaped = _call(argv)
    if _known_bug(rc, err):
        reject()
    first = argv[0] if argv and argv[0] in SUBCOMMANDS + ("--help", "--version") else "(other)"
    event(f"{first}: exit {rc}")  # pytest --hypothesis-show-statistics
    _check_outcome(argv, rc, out, err, escaped)


_LAUNCH = ["--no-figures", "--quiet"]


@pytest.mark.parametrize("argv", [
    pytest.param(["presets", "a\nb"], id="unrecognized-newline"),
    pytest.param(["presets", "\x0c"], id="unrecognized-formfeed"),
    pytest.param(["run", "pseudosteady", "--quiet", "x\ny"], id="run-unrecognized-newline"),
    pytest.param(["sweep-plot", "d", "--x", "a", "--y", "b", "--color", "c", "--lo=\n"], id="ambiguous-newline"),
])
def test_regression_argparse_line_break(argv):
    """argparse quoted a token with a line break raw: two lines on stderr (fixed in
    cli.common.Parser.error)."""
    rc, out, err, escaped = _call(argv)
    _check_outcome(argv, rc, out, err, escaped)


@pytest.mark.parametrize("argv", [
    pytest.param(["run", LONG_NAME], id="run-source"),
    pytest.param(["run", f"{LONG_NAME}.toml"], id="run-source-toml"),
    pytest.param(["run", "pseudosteady", "--out", LONG_NAME, *_LAUNCH], id="run-out"),
    pytest.param(["reproduce", "--out", LONG_NAME], id="reproduce-out"),
    pytest.param(["sound", LONG_NAME], id="sound-result"),
    pytest.param(["animate", LONG_NAME], id="animate-result"),
    pytest.param(["sweep-plot", LONG_NAME, "--x", "a", "--y", "b", "--color", "c"], id="sweep-plot-dir"),
])
def test_regression_long_path(argv, no_long_work, tmp_path, monkeypatch):
    """Path.exists()/is_dir() raise OSError(ENAMETOOLONG) for a 300-byte name and main() exited 1;
    now bad input, exit 2, one line."""
    monkeypatch.chdir(tmp_path)
    rc, out, err, escaped = _call(argv)
    _check_outcome(argv, rc, out, err, escaped)


@given(data=st.data())
@_settings(60)
def test_run_with_random_overrides(data, no_long_work):
    """``run PRESET --set ...`` with several random field values at once (the cross-field
    rules, the initial state, the initial contact force): launched or one line and exit 2."""
    preset = data.draw(st.sampled_from(PRESETS), label="preset")
    base = _preset(preset)
    keys = data.draw(st.lists(st.sampled_from(sorted(FIELDS)), min_size=1, max_size=4, unique=True), label="fields")
    sets = []
    for key in keys:
        sets += ["--set", f"{key}={_set_text(data.draw(field_value(key, base), label=key))}"]
    with tempfile.TemporaryDirectory() as tmp:
        argv = ["run", preset, *sets, "--out", str(Path(tmp) / "o"), "--no-figures", "--quiet"]
        rc, out, err, escaped = _call(argv)
    if _known_bug(rc, err):
        reject()
    event(f"exit {rc}")
    _check_outcome(argv, rc, out, err, escaped)


# ---------------------------------------------------------------------------------------------
# a real process: nothing but one line reaches the terminal
SUBPROCESS_CASES = {
    "malformed": "[disk\nradius = 0.3\n",
    "nan": "[disk]\nradius = nan\n",
    "unknown key": "[disk]\nradius = 0.3\nradiuss = 0.3\n",
    "wrong type": "[run]\nt_end = [1, 2]\n",
    "deep nesting": "[disk]\nradius = " + "[" * 5000 + "\n",
    "huge integer": "[disk]\nradius = " + "1" * 5000 + "\n",
    "not utf-8": b"[disk]\nradius = \xff\xfe\n",
    "undecodable file name": "[disk\n",
}


@pytest.mark.parametrize("name", list(SUBPROCESS_CASES))
def test_subprocess_bad_file(name, tmp_path):
    doc = SUBPROCESS_CASES[name]
    p = tmp_path / ("bad.toml" if name != "undecodable file name" else os.fsdecode(b"bad\xff.toml"))
    p.write_bytes(doc if isinstance(doc, bytes) else doc.encode())
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(Path(eulerdisk.__file__).parents[1]), *filter(None, [os.environ.get("PYTHONPATH")])]))
    r = subprocess.run([sys.executable, "-m", "eulerdisk", "run", str(p), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120, env=env, cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    assert len(r.stderr.splitlines()) == 1, r.stderr
    assert r.stderr.startswith("eulerdisk: error: "), r.stderr
    assert r.stdout == ""


# ---------------------------------------------------------------------------------------------
# regressions: what the properties above found in the configuration layer (fixed in config.py)
def _refused(make, *needles) -> ConfigError:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", config_mod.ThinPlateWarning)
        with pytest.raises(ConfigError) as info:
            make()
    _assert_one_line(info.value)
    for needle in needles:
        assert needle in str(info.value), str(info.value)
    return info.value


def test_regression_name_too_long(tmp_path, monkeypatch, no_long_work):
    """A 300-byte file name: is_dir() raised OSError(ENAMETOOLONG) out of read_toml."""
    monkeypatch.chdir(tmp_path)
    _refused(lambda: Config.from_toml(LONG_NAME), "cannot read the config file", "too long")
    rc, out, err, escaped = _call(["sweep", LONG_NAME, "--dry-run"])
    _check_outcome(["sweep", "LONG"], rc, out, err, escaped)
    assert rc == 2 and "cannot read the sweep file" in err


@pytest.mark.parametrize("text", ["[disk]\nradius = " + "[" * 5000, "[disk]\nradius = " + "{a = " * 3000])
def test_regression_nesting_too_deep(text, tmp_path):
    """tomllib recursed into RecursionError, out of read_toml and of --set."""
    (tmp_path / "deep.toml").write_text(text)
    _refused(lambda: Config.from_toml(tmp_path / "deep.toml"), "malformed TOML", "nested too deeply")
    _refused(lambda: Config().with_overrides(["disk.radius=" + "[" * 5000]), "disk.radius", "is not a number")


def test_regression_integer_of_5000_digits(tmp_path):
    """int() refuses more than 4300 digits with a ValueError that read_toml let through."""
    (tmp_path / "digits.toml").write_text("[disk]\nradius = " + "1" * 5000)
    _refused(lambda: Config.from_toml(tmp_path / "digits.toml"), "malformed TOML", "cannot be read")
    # --set falls back to the text, which float() reads as inf
    _refused(lambda: Config().with_overrides(["disk.radius=" + "1" * 5000]), "disk.radius", "not finite")


@pytest.mark.parametrize("key", ["disk.radius", "dissipation.sgn", "model.rigid", "description"])
def test_regression_message_of_a_huge_integer(key, tmp_path):
    """The message's repr() of an integer of 5000 hex digits raised ValueError (the default
    int-to-str digit limit); the message is now bounded and one line."""
    huge = "0x" + "f" * 5000
    if key == "description":
        text = f"description = {huge}\n"
    else:
        sec, name = key.split(".")
        text = f"[{sec}]\n{name} = {huge}\n"
    (tmp_path / "huge.toml").write_text(text)
    err = _refused(lambda: Config.from_toml(tmp_path / "huge.toml"), key)
    assert len(str(err)) < 300, str(err)
    _refused(lambda: Config().replace({key: int(huge, 16)}), key)
    _refused(lambda: Config().with_overrides([f"{key}={huge}"]), key)


@pytest.mark.parametrize("changes, needle", [
    ({"disk.radius": 5e299}, "the mass"),  # R**2 overflowed in Config.mass (exit 1, "solver failed")
    ({"disk.density": 1e-300, "disk.radius": 1e104, "disk.thickness": 1e103}, "bending stiffness"),  # c**3
    ({"disk.density": 1e-310, "disk.radius": 1e5, "disk.thickness": 1e-20}, "k^2"),  # rho c R -> 0: k_per_s / 0
    ({"disk.density": 1e-320, "disk.radius": 1e-5, "disk.thickness": 1e-6}, "the mass"),  # m underflows to 0
], ids=["mass-overflow", "stiffness-overflow", "k-underflow", "mass-underflow"])
def test_regression_scales_of_the_disk(changes, needle, tmp_path, no_long_work):
    """Fields each in range whose mass, bending stiffness or k overflow or underflow together."""
    _refused(lambda: Config().replace(changes), "disk", needle)
    sets = [a for k, v in changes.items() for a in ("--set", f"{k}={v!r}")]
    argv = ["run", "pseudosteady", *sets, "--out", str(tmp_path / "o"), *_LAUNCH]
    rc, out, err, escaped = _call(argv)
    _check_outcome(argv, rc, out, err, escaped)
    assert rc == 2 and needle in err, err


def test_regression_too_many_samples(tmp_path, no_long_work):
    """t_end / output_dt = inf stopped ``run`` with OverflowError in the sample count (exit 1,
    "solver failed"); the config now refuses more than 2**53 samples."""
    _refused(lambda: Config().replace({"run.t_end": 1e300, "run.output_dt": 1e-300}), "run.output_dt", "2**53")
    _refused(lambda: Config().replace({"run.t_end": 1.0, "run.output_dt": 1e-16}), "run.output_dt")
    Config().replace({"run.t_end": 1.0, "run.output_dt": 1e-15})  # 1e15 < 2**53: accepted
    argv = ["run", "pseudosteady", "--set", "run.t_end=1e300", "--set", "run.output_dt=1e-300",
            "--out", str(tmp_path / "o"), *_LAUNCH]
    rc, out, err, escaped = _call(argv)
    _check_outcome(argv, rc, out, err, escaped)
    assert rc == 2 and "run.output_dt" in err


@pytest.mark.parametrize("text, shown", [('"" = 1', "''"), ('[" "]\nx = 1', "' '"), ('[disk]\n"" = 1', "disk.")])
def test_regression_blank_names(text, shown, tmp_path):
    """A section or key named "" gave ": unknown section", naming nothing."""
    (tmp_path / "blank.toml").write_text(text)
    err = _refused(lambda: Config.from_toml(tmp_path / "blank.toml"), "unknown")
    assert str(err).startswith(shown + ":"), str(err)


def test_regression_scales_do_not_refuse_the_presets():
    for name in PRESETS:
        _assert_valid(_preset(name))
