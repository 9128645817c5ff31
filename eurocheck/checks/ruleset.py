"""Load the rule files of ``rules/`` into a :class:`RuleSet`.

A rule file holds one standard::

    standard: EN 1991-2
    edition: "2003"
    title: Actions on structures - Traffic loads on bridges
    rules:
      <key>:                      # the rule's id is "<file stem>.<key>", e.g. "en1991-2.phi2"
        clause: "6.4.6.3.1(2), Table 6.6"
        title: Lower limit of the damping ratio
        provenance: recommended   # confirmed | recommended | user
        evidence: S               # tag(s): V2, V1, C, S, R, X ("S, C" for several), see below
        source: where the value comes from
        note: how the rule is applied, what is not encoded
        params: {name: "30 Hz", other: 1.2, list: [0 m, 3 m]}
        formula: "0.5 + 0.125 * (20 - L) if L < 20 else 0.5"   # or formulas: {name: {...}}
        inputs: {L: m}            # the unit each formula input is written in
        unit: ""                  # the unit of the formula's result ("%" is converted)
        bounds: [0.0, null]       # optional clamp of the result (in ``unit``)
        table: {columns: {train: "", N: "", D: m}, rows: [[A1, 18, 18]]}
        applies: {construction: [steel]}   # applicability conditions the procedure reads
        expects: {Q_lim: N}       # the dimension of a parameter shipped as null (user-supplied)

Quantities are converted to SI floats on loading; the text as written is kept for the report.
Unknown keys are errors. Evidence: V2 = agreed by two or more independent public sources, V1 =
found in one public source, C = supported by a consistency calculation, S = recommended value
as known from the standard, not confirmed against the licensed text, R = recalled, uncertain,
X = not found in any public source. Provenance: ``confirmed`` needs evidence V2; ``recommended`` is the
value as known from the standard (S, C, V1, or R with a "user must confirm" note); ``user``
means the value comes from the user (an overlay). Overlays (national annexes in
``rules/annexes/``, the user's files) are applied by :func:`eurocheck.checks.overlay.apply_overlays`.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML

from eurocheck.checks import expr
from eurocheck.resources import rules_dir
from eurocheck.units import UnitError, parse_quantity, ureg

__all__ = ["Formula", "Rule", "RuleError", "RuleSet", "Table", "load_ruleset"]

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

    def __call__(self, **values_si: float) -> float:
        """Evaluate with SI inputs; return the SI result, clamped to the bounds."""
        missing = set(self.inputs) - set(values_si)
        if missing:
            raise expr.FormulaError(f"formula {self.text!r} needs {sorted(missing)}")
        tree, input_factors, result_factor = _compiled(self)
        variables = {
            name: float(values_si[name]) / factor for name, factor in input_factors.items()
        }
        result = expr.evaluate(tree, variables)
        lo, hi = self.bounds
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


class RuleSet(Mapping[str, Rule]):
    """The rules in effect: every standard's file, with any overlays applied."""

    def __init__(self, rules: Mapping[str, Rule], files: Sequence[Path], digest: str):
        self._rules = dict(rules)
        self.files = list(files)
        self.sha256 = digest

    def __getitem__(self, key: str) -> Rule:
        try:
            return self._rules[key]
        except KeyError:
            near = _nearest(key, self._rules)
            hint = f" (did you mean {near!r}?)" if near else ""
            raise KeyError(f"no rule {key!r}{hint}") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._rules)

    def __len__(self) -> int:
        return len(self._rules)

    def param(self, rule_id: str, name: str) -> Any:
        """Shorthand for ``ruleset[rule_id].param(name)``."""
        return self[rule_id].param(name)


def _nearest(key: str, options: Mapping[str, Any] | Sequence[str]) -> str | None:
    import difflib

    match = difflib.get_close_matches(key, list(options), n=1, cutoff=0.6)
    return match[0] if match else None


def _si(text: Any, where: str) -> Param:
    """Convert one parameter value as written into a :class:`Param`."""
    if isinstance(text, bool) or text is None:
        return Param(text, "", str(text))
    if isinstance(text, int | float):
        return Param(float(text), "", str(text))
    if isinstance(text, list):
        items = [_si(t, where) for t in text]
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


def _table(raw: Mapping[str, Any], where: str) -> Table:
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


def _formula(raw: Mapping[str, Any], where: str) -> Formula:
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
        near = _nearest(unknown[0], RULE_KEYS)
        hint = f" (did you mean {near!r}?)" if near else ""
        raise RuleError(f"{where}: rule {key!r} has unknown key {unknown[0]!r}{hint}")
    if raw["provenance"] not in PROVENANCES:
        raise RuleError(f"{where}: provenance {raw['provenance']!r} is not one of {PROVENANCES}")
    params = {}
    for name, value in (raw.get("params") or {}).items():
        try:
            params[str(name)] = _si(value, f"{where}.params.{name}")
        except UnitError as exc:
            raise RuleError(f"{where}.params.{name}: {exc}") from None
    formulas = {}
    if "formula" in raw:
        formulas["formula"] = _formula(raw, where)
    for name, sub in (raw.get("formulas") or {}).items():
        formulas[str(name)] = _formula(sub, f"{where}.formulas.{name}")
    table = _table(raw["table"], f"{where}.table") if "table" in raw else None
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
        raw=_plain(raw),
    )


def _plain(node: Any) -> Any:
    if isinstance(node, Mapping):
        return {str(k): _plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    return node


def read_yaml(path: Path) -> Any:
    """Read a YAML file with ruamel (round-trip, so nodes keep their line numbers)."""
    yaml = YAML(typ="rt")
    try:
        with path.open(encoding="utf-8") as fh:
            return yaml.load(fh)
    except Exception as exc:
        raise RuleError(f"{path}: cannot read YAML: {exc}") from None


def load_base_rules(folder: Path | None = None) -> tuple[dict[str, Rule], list[Path]]:
    """Load every standard's file in ``folder`` (default: the shipped ``rules/``)."""
    folder = folder or rules_dir()
    rules: dict[str, Rule] = {}
    files = sorted(p for p in folder.glob("*.yaml"))
    for path in files:
        doc = read_yaml(path)
        if not isinstance(doc, Mapping) or "rules" not in doc or "standard" not in doc:
            raise RuleError(f"{path}: a rule file needs 'standard' and 'rules'")
        for key, raw in doc["rules"].items():
            where = f"{path.name}:{_line(doc['rules'], key)}: rules.{key}"
            rule = parse_rule(path.stem, str(doc["standard"]), str(key), raw, where)
            rules[rule.id] = rule
    return rules, files


def _line(mapping: Any, key: str) -> int:
    try:
        return mapping.lc.key(key)[0] + 1
    except Exception:
        return 0


def digest_files(files: Sequence[Path]) -> str:
    """SHA-256 over the rule files in effect (names and bytes), for the report's traceability."""
    h = hashlib.sha256()
    for path in files:
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def load_ruleset(annex: str | None = None, overlays: Sequence[Path] = ()) -> RuleSet:
    """Load the shipped rules, then apply a national annex and the user's overlay files.

    Parameters
    ----------
    annex
        Name of an overlay in ``rules/annexes/`` (file stem), or None.
    overlays
        Paths of the user's own overlay files, applied after the annex.
    """
    rules, files = load_base_rules()
    if annex or overlays:
        from eurocheck.checks.overlay import apply_overlays

        rules, extra = apply_overlays(rules, annex, list(overlays))
        files = files + extra
    return RuleSet(rules, files, digest_files(files))
