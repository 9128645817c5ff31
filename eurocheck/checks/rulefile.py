"""The rule-file format: rules, their parameters, formulas and tables, and how one is parsed.

:mod:`eurocheck.checks.ruleset` loads the shipped files with these functions and
:mod:`eurocheck.checks.overlay` parses the changes of an overlay with the same ones, so that a
value means the same in both. The file format is described in :mod:`eurocheck.checks.ruleset`.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from ruamel.yaml import YAML

from eurocheck.checks import expr
from eurocheck.units import UnitError, parse_quantity, ureg

__all__ = [
    "PROVENANCES",
    "RULE_KEYS",
    "Formula",
    "Param",
    "Rule",
    "RuleError",
    "Table",
    "formula_from_raw",
    "key_line",
    "nearest",
    "param_from_text",
    "parse_rule",
    "plain",
    "read_yaml",
    "table_from_raw",
]

PROVENANCES = ("confirmed", "recommended", "user")
RULE_KEYS = (
    "clause", "title", "provenance", "evidence", "source", "note", "params", "formula",
    "inputs", "unit", "bounds", "formulas", "table", "applies", "expects",
)  # fmt: skip


class RuleError(ValueError):
    """A rule file (or overlay) that is malformed; the message names the file and key."""


@dataclass(frozen=True)
class Param:
    """One rule parameter: the SI value, its SI unit and the text as written."""

    value: Any  # float, list of floats, or a plain string
    unit: str  # SI unit of ``value`` ('' for pure numbers and text)
    text: str  # as written in the rule file


@dataclass(frozen=True)
class Formula:
    """A closed-form clause formula, evaluated by :mod:`eurocheck.checks.expr`."""

    text: str
    inputs: Mapping[str, str]  # name -> unit the input is written in
    unit: str = ""  # unit of the result as the formula computes it
    bounds: tuple[float | None, float | None] = (None, None)

    def __call__(self, **values_si: Any) -> Any:
        """Evaluate with SI inputs; return the SI result, clamped to the bounds.

        Inputs may be numbers or numpy arrays of one shape (a whole envelope column): the
        result is then an array. A formula whose functions or conditions need single numbers
        raises :class:`TypeError` or :class:`ValueError` on arrays.
        """
        missing = set(self.inputs) - set(values_si)
        if missing:
            raise expr.FormulaError(f"formula {self.text!r} needs {sorted(missing)}")
        tree, input_factors, result_factor = _compiled(self)
        arrays = any(isinstance(values_si[n], np.ndarray) for n in input_factors)
        as_number = (lambda v: np.asarray(v, dtype=float)) if arrays else float
        variables = {
            name: as_number(values_si[name]) / factor for name, factor in input_factors.items()
        }
        result = expr.evaluate(tree, variables)
        lo, hi = self.bounds
        if arrays:
            result = np.clip(result, lo, hi) if (lo is not None or hi is not None) else result
        else:
            if lo is not None:
                result = max(result, lo)
            if hi is not None:
                result = min(result, hi)
        return result * result_factor


@cache
def _unit_factor(unit: str) -> float:
    """SI magnitude of one ``unit`` (e.g. 0.01 for '%', 1000 for 'kN')."""
    return float(ureg.Quantity(1.0, unit or "").to_base_units().magnitude)


def _compiled(formula: Formula) -> tuple[Any, dict[str, float], float]:
    """The parsed formula and its unit factors, computed once per formula (hot in sweeps)."""
    cached = formula.__dict__.get("_compiled")
    if cached is None:
        factors = {name: _unit_factor(unit) for name, unit in formula.inputs.items()}
        cached = (expr.compile_formula(formula.text), factors, _unit_factor(formula.unit))
        object.__setattr__(formula, "_compiled", cached)
    return cached


@dataclass(frozen=True)
class Table:
    """A table of a rule, rows as dicts of SI values (text columns stay strings)."""

    columns: Mapping[str, str]  # column -> unit as written
    rows: tuple[Mapping[str, Any], ...]

    def column(self, name: str) -> list[Any]:
        return [row[name] for row in self.rows]

    def row(self, **match: Any) -> Mapping[str, Any]:
        for row in self.rows:
            if all(row.get(k) == v for k, v in match.items()):
                return row
        raise KeyError(f"no row with {match}")


@dataclass(frozen=True)
class Rule:
    """One criterion or data item of a standard, with its clause and provenance."""

    id: str
    standard: str
    clause: str
    title: str
    provenance: str
    evidence: str = ""
    source: str = ""
    note: str = ""
    params: Mapping[str, Param] = field(default_factory=dict)
    formulas: Mapping[str, Formula] = field(default_factory=dict)
    table: Table | None = None
    applies: Mapping[str, Any] = field(default_factory=dict)
    raw: Mapping[str, Any] = field(default_factory=dict, repr=False)
    changed_by: tuple[str, ...] = ()  # names of the overlays that changed this rule, in order

    def param(self, name: str) -> Any:
        """The SI value of parameter ``name``."""
        try:
            return self.params[name].value
        except KeyError:
            raise KeyError(f"rule {self.id} has no parameter {name!r}") from None

    @property
    def formula(self) -> Formula:
        """The rule's single formula (``formula:`` in the file)."""
        if "formula" not in self.formulas:
            raise KeyError(f"rule {self.id} has no single formula; it has {sorted(self.formulas)}")
        return self.formulas["formula"]


def nearest(key: str, options: Mapping[str, Any] | Sequence[str]) -> str | None:
    """The closest of ``options`` to a mistyped ``key`` (for "did you mean"), or None."""
    match = difflib.get_close_matches(key, list(options), n=1, cutoff=0.6)
    return match[0] if match else None


def param_from_text(text: Any, where: str) -> Param:
    """Convert one parameter value as written into a :class:`Param`."""
    if isinstance(text, bool) or text is None:
        return Param(text, "", str(text))
    if isinstance(text, int | float):
        return Param(float(text), "", str(text))
    if isinstance(text, list):
        items = [param_from_text(t, where) for t in text]
        units = {p.unit for p in items}
        if len(units) > 1:
            raise RuleError(f"{where}: list mixes dimensions {sorted(units)}")
        text_out = "[" + ", ".join(p.text for p in items) + "]"
        return Param([p.value for p in items], units.pop() if units else "", text_out)
    if isinstance(text, str):
        try:
            q = ureg.Quantity(text.replace("·", "*"))
        except Exception:
            return Param(text, "", text)  # a plain word, e.g. "ballasted"
        if not hasattr(q, "units"):
            return Param(float(q), "", text)
        base = q.to_base_units()
        unit = "" if base.dimensionless else f"{base.units:~C}"
        return Param(float(base.magnitude), unit, text)
    raise RuleError(f"{where}: cannot read value {text!r}")


def table_from_raw(raw: Mapping[str, Any], where: str) -> Table:
    """A rule's ``table:`` (columns with units, rows) with SI values."""
    try:
        columns = dict(raw["columns"])
        rows_raw = raw["rows"]
    except (KeyError, TypeError):
        raise RuleError(f"{where}: a table needs 'columns' (name: unit) and 'rows'") from None
    rows = []
    for i, row in enumerate(rows_raw):
        if len(row) != len(columns):
            raise RuleError(
                f"{where}: row {i + 1} has {len(row)} values for {len(columns)} columns"
            )
        out: dict[str, Any] = {}
        for (name, unit), value in zip(columns.items(), row, strict=True):
            if unit and isinstance(value, int | float) and not isinstance(value, bool):
                out[name] = parse_quantity(
                    f"{value} {unit}", str(ureg.Quantity(1, unit).to_base_units().units)
                )
            else:
                out[name] = value if isinstance(value, str) else float(value)
        rows.append(out)
    return Table(columns, tuple(rows))


def formula_from_raw(raw: Mapping[str, Any], where: str) -> Formula:
    """A rule's ``formula:`` with its ``inputs``, ``unit`` and ``bounds``, checked."""
    text = str(raw["formula"])
    try:
        tree = expr.compile_formula(text)
    except expr.FormulaError as exc:
        raise RuleError(f"{where}: {exc}") from None
    inputs = {str(k): str(v) for k, v in (raw.get("inputs") or {}).items()}
    unknown = expr.names(tree) - set(inputs)
    if unknown:
        raise RuleError(
            f"{where}: formula uses {sorted(unknown)} without declaring them in 'inputs'"
        )
    for name, unit in inputs.items():
        try:
            ureg.Unit(unit) if unit else None
        except Exception:
            raise RuleError(f"{where}: input {name!r} has an unknown unit {unit!r}") from None
    bounds = raw.get("bounds") or [None, None]
    return Formula(text, inputs, str(raw.get("unit", "")), (bounds[0], bounds[1]))


def parse_rule(file_id: str, standard: str, key: str, raw: Mapping[str, Any], where: str) -> Rule:
    """Build one :class:`Rule` from its mapping in a rule file."""
    for required in ("clause", "title", "provenance"):
        if required not in raw:
            raise RuleError(f"{where}: rule {key!r} has no {required!r}")
    unknown = sorted(set(map(str, raw)) - set(RULE_KEYS))
    if unknown:
        near = nearest(unknown[0], RULE_KEYS)
        hint = f" (did you mean {near!r}?)" if near else ""
        raise RuleError(f"{where}: rule {key!r} has unknown key {unknown[0]!r}{hint}")
    if raw["provenance"] not in PROVENANCES:
        raise RuleError(f"{where}: provenance {raw['provenance']!r} is not one of {PROVENANCES}")
    params = {}
    for name, value in (raw.get("params") or {}).items():
        try:
            params[str(name)] = param_from_text(value, f"{where}.params.{name}")
        except UnitError as exc:
            raise RuleError(f"{where}.params.{name}: {exc}") from None
    formulas = {}
    if "formula" in raw:
        formulas["formula"] = formula_from_raw(raw, where)
    for name, sub in (raw.get("formulas") or {}).items():
        formulas[str(name)] = formula_from_raw(sub, f"{where}.formulas.{name}")
    table = table_from_raw(raw["table"], f"{where}.table") if "table" in raw else None
    return Rule(
        id=f"{file_id}.{key}",
        standard=standard,
        clause=str(raw["clause"]),
        title=str(raw["title"]),
        provenance=str(raw["provenance"]),
        evidence=str(raw.get("evidence", "")),
        source=str(raw.get("source", "")),
        note=str(raw.get("note", "")),
        params=params,
        formulas=formulas,
        table=table,
        applies=dict(raw.get("applies") or {}),
        raw=plain(raw),
    )


def plain(node: Any) -> Any:
    """A ruamel tree as plain dicts, lists and scalars."""
    if isinstance(node, Mapping):
        return {str(k): plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [plain(v) for v in node]
    return node


def read_yaml(path: Path) -> Any:
    """Read a YAML file with ruamel (round-trip, so nodes keep their line numbers)."""
    yaml = YAML(typ="rt")
    try:
        with path.open(encoding="utf-8") as fh:
            return yaml.load(fh)
    except Exception as exc:
        raise RuleError(f"{path}: cannot read YAML: {exc}") from None


def key_line(mapping: Any, key: str) -> int:
    """The 1-based line of ``key`` in a ruamel mapping (0 when unknown)."""
    try:
        return mapping.lc.key(key)[0] + 1
    except Exception:
        return 0
