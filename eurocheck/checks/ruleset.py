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
from functools import lru_cache
from pathlib import Path
from typing import Any

from eurocheck.checks import rulecache
from eurocheck.checks.overlay import apply_overlays
from eurocheck.checks.rulefile import (
    PROVENANCES,
    Formula,
    Param,
    Rule,
    RuleError,
    Table,
    key_line,
    nearest,
    parse_rule,
    read_yaml,
)
from eurocheck.resources import rules_dir

__all__ = [
    "PROVENANCES",
    "Formula",
    "Param",
    "Rule",
    "RuleError",
    "RuleSet",
    "Table",
    "digest_files",
    "load_base_rules",
    "load_ruleset",
]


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
            near = nearest(key, self._rules)
            hint = f" (did you mean {near!r}?)" if near else ""
            raise KeyError(f"no rule {key!r}{hint}") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._rules)

    def __len__(self) -> int:
        return len(self._rules)

    def param(self, rule_id: str, name: str) -> Any:
        """Shorthand for ``ruleset[rule_id].param(name)``."""
        return self[rule_id].param(name)


def load_base_rules(folder: Path | None = None) -> tuple[dict[str, Rule], list[Path]]:
    """Load every standard's file in ``folder`` (default: the shipped ``rules/``).

    Parsed once per process for the same files (names, sizes and modification times), as a
    command needs the rules twice (checking the case file, then running it), and kept between
    processes by :mod:`eurocheck.checks.rulecache` (the parse takes 0.15 s, the cache 2 ms).
    Rules are immutable, so sharing them is safe.
    """
    folder = (folder or rules_dir()).resolve()
    files = sorted(p for p in folder.glob("*.yaml"))
    stamp = tuple((p.name, p.stat().st_size, p.stat().st_mtime_ns) for p in files)
    rules, files = _parse_base_rules(folder, stamp)
    return dict(rules), list(files)


@lru_cache(maxsize=8)
def _parse_base_rules(folder: Path, stamp: tuple) -> tuple[dict[str, Rule], list[Path]]:
    files = [folder / name for name, _, _ in stamp]
    return rulecache.cached(files, lambda: _parse_files(files)), files


def _parse_files(files: Sequence[Path]) -> dict[str, Rule]:
    rules: dict[str, Rule] = {}
    for path in files:
        doc = read_yaml(path)
        if not isinstance(doc, Mapping) or "rules" not in doc or "standard" not in doc:
            raise RuleError(f"{path}: a rule file needs 'standard' and 'rules'")
        for key, raw in doc["rules"].items():
            where = f"{path.name}:{key_line(doc['rules'], key)}: rules.{key}"
            rule = parse_rule(path.stem, str(doc["standard"]), str(key), raw, where)
            rules[rule.id] = rule
    return rules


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
        rules, extra = apply_overlays(rules, annex, list(overlays))
        files = files + extra
    return RuleSet(rules, files, digest_files(files))
