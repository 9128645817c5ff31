"""Units at the edges: parse quantities written with units and convert them once to SI floats.

Kernels never see units. ``parse_quantity("35 GPa", "Pa")`` returns ``3.5e10``.
"""

from __future__ import annotations

import math
import sys
from functools import lru_cache


def _import_pint():
    """``import pint``, without the ``dask.base`` it imports whenever dask is installed.

    pint looks for dask (``pint.compat``: ``find_spec("dask")``) to support dask arrays of
    quantities, and then imports ``dask.base``: 0.2 s of every command where the ``cluster``
    extra is installed. eurocheck gives pint floats and numpy arrays only, so dask is hidden
    while pint is imported (a ``None`` entry in ``sys.modules`` makes ``find_spec`` answer
    "absent") and the entry is removed at once, so that dask imports as usual afterwards. Where
    dask is already imported nothing is hidden."""
    hide = "dask" not in sys.modules
    if hide:
        sys.modules["dask"] = None  # type: ignore[assignment]
    try:
        import pint
    finally:
        if hide:
            del sys.modules["dask"]
    return pint


pint = _import_pint()

__all__ = [
    "AMBIGUOUS_UNITS",
    "UnitError",
    "check_units",
    "parse_quantity",
    "parse_unit",
    "to_unit",
    "ureg",
]


@lru_cache(maxsize=1)
def _registry() -> pint.UnitRegistry:
    # pint parses its definitions file on every start (0.2 s); its own cache in the user's cache
    # folder makes that 0.02 s. Without a writable cache folder pint parses as before.
    try:
        reg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True, cache_folder=":auto:")
    except Exception:  # pragma: no cover - a read-only or missing cache folder
        reg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    reg.define("percent_ = 0.01 = %")  # '1 %' -> 0.01
    reg.define("permille = 0.001 = ‰")
    return reg


ureg = _registry()


class UnitError(ValueError):
    """A value whose unit is missing, unknown, ambiguous or of the wrong dimension."""


_TONNE = "t (or tonne, Mg) for metric tonnes of 1000 kg"
#: Units pint knows that a bridge engineer could type meaning something else: refused, with the
#: metric unit to write instead (pint's name → what pint reads, what to write). ``ton`` is the
#: US short ton (907.18 kg, 9.3 % below a tonne) and ``long_ton`` the imperial one; ``cwt`` is
#: 100 lb in pint but 112 lb in the UK; ``mt`` ("metric ton" to some) is a millitonne (1 kg).
AMBIGUOUS_UNITS: dict[str, tuple[str, str]] = {
    "ton": ("the US short ton (907.18 kg)", _TONNE),
    "long_ton": ("the imperial long ton (1016.05 kg)", _TONNE),
    "UK_ton": ("the imperial long ton (1016.05 kg)", _TONNE),
    "US_ton": ("the US short ton (907.18 kg)", _TONNE),
    "hundredweight": ("the US hundredweight (45.36 kg; 50.80 kg in the UK)", "kg or t"),
    "long_hundredweight": ("the imperial hundredweight (50.80 kg)", "kg or t"),
    "UK_hundredweight": ("the imperial hundredweight (50.80 kg)", "kg or t"),
    "force_ton": ("the US short ton-force (8.90 kN)", "kN (or tf for a metric tonne-force)"),
    "force_long_ton": ("the imperial ton-force (9.96 kN)", "kN (or tf for a metric tonne-force)"),
    "tesla": ("the tesla (magnetic flux density)", _TONNE),
}
#: Prefixed metric tonnes that are a trap (``mt`` is read as millitonne, 1 kg).
_AMBIGUOUS_PREFIXED = {("milli", "metric_ton"): ("a millitonne (1 kg)", _TONNE)}


def check_units(units: object, written: str) -> None:
    """Raise :class:`UnitError` if ``units`` (a pint unit or quantity) uses an ambiguous unit."""
    names = getattr(units, "_units", None)
    if names is None:
        names = getattr(getattr(units, "units", None), "_units", {})
    for name in names:
        for prefix, base, _suffix in ureg.parse_unit_name(name):
            what = AMBIGUOUS_UNITS.get(base) or _AMBIGUOUS_PREFIXED.get((prefix, base))
            if what is not None:
                read_as, write = what
                try:
                    symbol = ureg.get_symbol(name)
                except Exception:  # pragma: no cover - every unit pint parsed has a symbol
                    symbol = name
                raise UnitError(
                    f"{written!r}: the unit {symbol!r} is ambiguous (pint reads it as {read_as}); "
                    f"write {write}"
                )


def parse_unit(text: str) -> pint.Unit:
    """A unit written alone (``kN``, ``t``), refusing ambiguous ones; :class:`UnitError`."""
    cleaned = str(text).strip().replace("·", "*").replace("²", "**2").replace("³", "**3")
    try:
        unit = ureg.Unit(cleaned)
    except Exception:
        raise UnitError(f"unknown unit {text!r}") from None
    check_units(unit, str(text))
    return unit


def _quantity(text: str) -> pint.Quantity:
    cleaned = text.strip().replace("·", "*").replace("²", "**2").replace("³", "**3")
    if not cleaned:
        raise UnitError("empty value")
    try:
        q = ureg.Quantity(cleaned)
    except Exception as exc:  # pint raises several unrelated types
        raise UnitError(f"cannot read {text!r} as a quantity ({exc.__class__.__name__})") from None
    if not isinstance(q, pint.Quantity):
        q = ureg.Quantity(float(q), "")
    check_units(q, text)
    return q


def parse_quantity(value: object, unit: str) -> float:
    """Convert ``value`` to a float in ``unit`` (an SI unit, or ``""`` for a pure number).

    Parameters
    ----------
    value
        A string with units (``"12 t/m"``), or a bare number. A bare number is accepted only for a
        dimensionless target (``unit == ""``); a dimensional target requires a unit.
    unit
        The unit the float is returned in, written for pint (``"kg/m"``, ``"N*m**2"``).

    Raises
    ------
    UnitError
        With a message that names the expected unit.
    """
    if isinstance(value, str):
        return _parse_text(value, unit)
    return _parse(value, unit)


@lru_cache(maxsize=4096)
def _parse_text(value: str, unit: str) -> float:
    """:func:`parse_quantity` of a written value, remembered: pint takes about 0.5 ms a value
    and a study's cells repeat the same few dozen values (a UnitError is not remembered)."""
    return _parse(value, unit)


def _parse(value: object, unit: str) -> float:
    target = ureg.Unit(unit) if unit else ureg.dimensionless
    expected = unit or "a pure number (or %)"
    if isinstance(value, bool):
        raise UnitError(f"expected a quantity in {expected}, got a boolean")
    if isinstance(value, int | float):
        if target.dimensionless:
            out = float(value)
        else:
            raise UnitError(
                f"{value!r} has no unit; write it with a unit of {_dim(target)}, e.g. '{value} {unit}'"
            )
    elif isinstance(value, str):
        q = _quantity(value)
        if q.dimensionless and not target.dimensionless and q.unitless:
            raise UnitError(
                f"{value!r} has no unit; write it with a unit of {_dim(target)}, e.g. '{value} {unit}'"
            )
        try:
            out = float(q.to(target).magnitude)
        except pint.DimensionalityError:
            raise UnitError(
                f"{value!r} is a {_dim(q.units)}, expected a {_dim(target)} (such as {unit or '%'})"
            ) from None
    else:
        raise UnitError(f"expected a quantity in {expected}, got {type(value).__name__}")
    if not math.isfinite(out):
        raise UnitError(f"{value!r} is not a finite number")
    return out


def to_unit(value_si: float, si_unit: str, display_unit: str) -> float:
    """Convert an SI float to ``display_unit`` (for reports and formula inputs)."""
    if si_unit == display_unit:
        return float(value_si)
    return float(ureg.Quantity(value_si, si_unit or "").to(display_unit or "").magnitude)


_DIMENSION_NAMES = {
    "[length]": "length",
    "[mass]": "mass",
    "[time]": "time",
    "[mass] / [length]": "mass per length",
    "[mass] / [length] / [time] ** 2": "pressure (stress)",
    "[length] / [time]": "speed",
    "[length] / [time] ** 2": "acceleration",
    "[mass] * [length] / [time] ** 2": "force",
    "[mass] / [time] ** 2": "stiffness (force per length)",
    "[length] ** 3 * [mass] / [time] ** 2": "bending stiffness (force × length²)",
    "[length] ** 2 * [mass] / [time] ** 2": "moment (force × length)",
    "[mass] / [length] ** 3": "density",
    "1 / [time]": "frequency",
    "[length] ** 4": "second moment of area",
    "[length] ** 2": "area",
}


def _dim(unit: pint.Unit) -> str:
    dims = ureg.get_dimensionality(unit)
    if not dims:
        return "pure number"
    key = str(dims)
    return _DIMENSION_NAMES.get(key, key)
