"""The case file (``bridge.yaml``): schema, YAML loading with line numbers, units to SI.

``load_case(path)`` returns a validated :class:`Case` whose quantities are SI floats, or raises
:class:`CaseError` listing *every* problem as ``file:line: key.path: message``.
"""

from __future__ import annotations

import difflib
import itertools
import re
import types
import typing
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    ValidationInfo,
    WithJsonSchema,
    field_validator,
    model_validator,
)
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq

from eurocheck.units import UnitError, parse_quantity

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_NODES",
    "MAX_SPANS",
    "MAX_STRING_CHARS",
    "MIN_TIME_STEP_S",
    "Case",
    "CaseError",
    "Problem",
    "case_input_table",
    "load_case",
    "parse_case_text",
    "tree_problems",
]

# --------------------------------------------------------------------------- input limits
# Generous bounds that no real bridge reaches, so that a mistyped or hostile input file is
# refused at once (with the limit in the message) instead of running out of memory or time.

#: Largest input file read (case, study, train, overlay files) [bytes]: 1 MiB. A case file is a
#: few kB, a train file some 20 bytes per axle.
MAX_FILE_BYTES = 1024 * 1024
#: Most values (mappings, lists and scalars) a YAML document may hold once its aliases are
#: expanded (a "billion laughs" alias bomb stops here). A case file holds about 50.
MAX_NODES = 100_000
#: Longest text value (or key) [characters], e.g. the description: about three pages.
MAX_STRING_CHARS = 10_000
#: Most spans of a bridge (the model size, hence run time and memory, grows with it).
MAX_SPANS = 50
#: Smallest time step the user may ask for [s] (the default follows the highest mode kept).
MIN_TIME_STEP_S = 1e-5


# --------------------------------------------------------------------------- quantities


def _quantity_parser(unit: str, what: str, example: str):
    def parse(value: Any) -> float:
        try:
            return parse_quantity(value, unit)
        except UnitError as exc:
            if "has no unit" in str(exc):
                raise ValueError(
                    f"{value!r} has no unit; write the {what} with its unit, e.g. '{example}'"
                ) from None
            raise ValueError(f"{exc}") from None

    parse.__name__ = f"parse_{what.replace(' ', '_')}"
    return parse


def Q(unit: str, what: str, example: str, **constraints: Any) -> Any:
    """An SI float field written in the case file as a quantity with units."""
    schema = {
        "anyOf": [{"type": "string"}, {"type": "number"}],
        "description": f"{what}, a quantity with units, e.g. '{example}'",
        "examples": [example],
    }
    return Annotated[
        float,
        BeforeValidator(_quantity_parser(unit, what, example)),
        WithJsonSchema(schema),
        Field(json_schema_extra={"si_unit": unit}, **constraints),
    ]


Length = Q("m", "length", "20 m", gt=0)
BendingStiffness = Q("N*m**2", "bending stiffness", "1.6211e10 N*m**2", gt=0)
MassPerLength = Q("kg/m", "mass per length", "10 t/m", gt=0)
Speed = Q("m/s", "speed", "250 km/h", gt=0)
Frequency = Q("Hz", "frequency", "30 Hz", gt=0)
Duration = Q("s", "time", "1 ms", gt=0)
TimeStep = Q("s", "time", "1 ms", ge=MIN_TIME_STEP_S)
Ratio = Q("", "ratio", "1 %", ge=0, lt=1)
VerticalStiffness = Q("N/m", "vertical spring stiffness", "2e9 N/m", ge=0)
RotationalStiffness = Q("N*m", "rotational spring stiffness", "1e10 N*m/rad", ge=0)


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


# --------------------------------------------------------------------------- bridge

Construction = Literal[
    "steel", "composite", "prestressed-concrete", "reinforced-concrete", "filler-beam"
]


class ElasticSupport(Strict):
    """A support line with springs; an omitted spring is rigid (vertical) or free (rotation)."""

    vertical: VerticalStiffness | None = Field(None, description="vertical spring; omitted = rigid")
    rotational: RotationalStiffness | None = Field(
        None, description="rotational spring; omitted = pinned"
    )


SupportSpec = Literal["pinned", "fixed"] | ElasticSupport


class Bridge(Strict):
    """The deck: spans, stiffness and mass (one value, or one per span), supports, track."""

    spans: list[Length] = Field(
        ...,
        min_length=1,
        max_length=MAX_SPANS,
        description=f"span lengths, e.g. [15 m, 20 m, 15 m] (at most {MAX_SPANS} spans)",
    )
    bending_stiffness: BendingStiffness | list[BendingStiffness] = Field(
        ...,
        description="EI, one value or one per span (lower-bound stiffness, EN 1991-2 6.4.6.3.3)",
    )
    mass: MassPerLength | list[MassPerLength] = Field(
        ..., description="mass per length incl. ballast and track, one value or one per span"
    )
    damping: Ratio | Literal["table"] = Field(
        ..., description="structural damping ratio ('1 %'), or 'table' for EN 1991-2 Table 6.6"
    )
    construction: Construction = Field(
        ..., description="construction type (selects the Table 6.6 row)"
    )
    supports: list[SupportSpec] = Field(
        ...,
        min_length=2,
        description="one per support line: pinned | fixed | {vertical, rotational}",
    )
    track: Literal["ballasted", "ballastless"] = Field(..., description="track on the deck")
    continuous: bool | None = Field(
        None, description="continuous deck (default: true when there is more than one span)"
    )
    cover_depth: Q("m", "length", "0.5 m", ge=0) | None = Field(
        None, description="cover incl. ballast to the top of the sleeper (Φ reduction, 6.4.5.2(2))"
    )
    determinant_length: Length | None = Field(
        None, description="override of the determinant length LΦ (Table 6.2)"
    )
    torsional_frequency: Frequency | None = Field(
        None, description="first torsional frequency nT (Figure 6.9), if known"
    )
    simple_structure: bool | None = Field(
        None, description="'simple structure' of Figure 6.9 note 1, if known"
    )
    element_length: Length | None = Field(
        None, description="finite-element length (default: from the highest mode kept)"
    )

    @field_validator("bending_stiffness", "mass")
    @classmethod
    def _one_or_per_span(cls, value: Any, info: ValidationInfo) -> Any:
        spans = info.data.get("spans")  # absent when the spans are invalid (reported there)
        if spans is not None and isinstance(value, list) and len(value) not in (1, len(spans)):
            n = len(spans)
            raise ValueError(
                f"{len(value)} values for {n} span{'s' if n > 1 else ''} (give one value or {n})"
            )
        return value

    @field_validator("supports")
    @classmethod
    def _one_per_support_line(cls, value: list[Any], info: ValidationInfo) -> list[Any]:
        spans = info.data.get("spans")
        if spans is not None and len(value) != len(spans) + 1:
            n = len(spans)
            raise ValueError(
                f"{len(value)} entries for {n} span{'s' if n > 1 else ''}: give one per support "
                f"line ({n + 1})"
            )
        return value

    def per_span(self, key: str) -> list[float]:
        """``bending_stiffness`` or ``mass`` as one SI value per span."""
        v = getattr(self, key)
        values = v if isinstance(v, list) else [v]
        return values * len(self.spans) if len(values) == 1 else list(values)

    @property
    def is_continuous(self) -> bool:
        return self.continuous if self.continuous is not None else len(self.spans) > 1

    @property
    def length_m(self) -> float:
        return float(sum(self.spans))


# --------------------------------------------------------------------------- line, analysis


class Line(Strict):
    """The railway line over the bridge."""

    max_line_speed: Speed = Field(..., description="maximum line speed at the site, e.g. 300 km/h")
    track_maintenance: Literal["careful", "standard"] = Field(
        "standard",
        description="careful (Φ2) or standard (Φ3) maintenance; EN 1991-2 6.4.5.2(3): Φ3 if unspecified",
    )
    classification_factor: Q("", "ratio", "1.33", gt=0) | None = Field(
        None,
        description="α for LM71 and SW/0 (EN 1991-2 6.3.2(3)); default: the recommended value in rules/",
    )


class Speeds(Strict):
    """Speed range of the sweep; omitted bounds come from EN 1991-2 6.4.6.2 (rules/)."""

    min: Speed | None = Field(None, description="lowest speed (default 40 m/s, EN 1991-2 6.4.6.2)")
    max: Speed | None = Field(None, description="highest speed (default 1.2 × max line speed)")
    step: Speed = Field(5 / 3.6, description="speed step (default 5 km/h)")
    refine: bool = Field(True, description="refine to 1 km/h around every resonant speed (eq. 6.9)")

    @model_validator(mode="after")
    def _ordered(self) -> Speeds:
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(
                f"min ({self.min * 3.6:g} km/h) is above max ({self.max * 3.6:g} km/h)"
            )
        return self


class HSLMB(Strict):
    """HSLM-B: N point forces at spacing d (EN 1991-2 Figure 6.14 values to be read by the user)."""

    N: int = Field(..., ge=1, le=100, description="number of point forces N (Figure 6.14)")
    d: Length = Field(..., description="spacing d (Figure 6.14)")


class ModesSpec(Strict):
    """Which modes to keep (default: the EN 1990 A2.4.4.2.1(4) cut-off from rules/)."""

    max_frequency: Frequency | None = Field(
        None, description="keep every mode up to this frequency"
    )
    count: int | None = Field(None, ge=1, le=200, description="keep at least this many modes")


class FigureA23(Strict):
    """EN 1990 A2.4.4.3.2 Figure A2.3 values, digitised by you from the licensed standard.

    eurocheck does not ship the curves (not publicly available); with this table the passenger
    comfort deflection check is evaluated, without it the check is not assessed.
    """

    source: str = Field(
        ..., min_length=3, description="where the values come from (edition, figure, digitisation)"
    )
    speeds: list[Speed] = Field(..., min_length=1, description="the speed of each curve, ascending")
    spans: list[Length] = Field(
        ..., min_length=2, description="spans at which the curves are read, ascending"
    )
    l_over_delta: list[list[Q("", "ratio", "600", gt=0)]] = Field(
        ..., description="L/δ limits, one row per speed, one value per span (b_v = 1.0 m/s²)"
    )

    @model_validator(mode="after")
    def _shape(self) -> FigureA23:
        if len(self.l_over_delta) != len(self.speeds) or any(
            len(r) != len(self.spans) for r in self.l_over_delta
        ):
            raise ValueError(
                f"l_over_delta must have {len(self.speeds)} rows (one per speed) of {len(self.spans)} values (one per span)"
            )
        for name, values in (("speeds", self.speeds), ("spans", self.spans)):
            if any(b <= a for a, b in itertools.pairwise(values)):
                raise ValueError(f"{name} must be strictly ascending")
        return self


Model = Literal["moving-force", "moving-force+additional-damping"]


class Analysis(Strict):
    """What to run."""

    trains: list[str] = Field(
        ["HSLM-A"],
        min_length=1,
        description="HSLM-A (all ten), HSLM-A3, HSLM-B, a library train, or a train file",
    )
    speeds: Speeds = Field(default_factory=Speeds)
    models: list[Model] = Field(["moving-force"], min_length=1, description="models to run")
    hslm_b: HSLMB | None = Field(
        None, description="N and d of HSLM-B (required when HSLM-B is analysed)"
    )
    modes: ModesSpec = Field(default_factory=ModesSpec)
    deck_point_spacing: Length | None = Field(
        None, description="output point spacing (default ≤ L/20 and ≤ 0.5 m)"
    )
    time_step: TimeStep | None = Field(
        None, description="time step (default from the highest mode kept)"
    )
    static_correction: bool = Field(
        False, description="mode-acceleration correction of displacements and moments"
    )
    load_distribution_length: Length | None = Field(
        None,
        description="spread each axle uniformly over this length (rails, sleepers, ballast; EN 1991-2 6.4.6.4); off if omitted",
    )
    both_directions: bool = Field(True, description="run asymmetric real trains in both directions")
    figure_a23: FigureA23 | None = Field(
        None,
        description="EN 1990 Figure A2.3 values for the comfort deflection check (not shipped)",
    )

    @field_validator("models", mode="before")
    @classmethod
    def _ttbi_not_yet(cls, value: Any) -> Any:
        if isinstance(value, list) and "ttbi" in value:
            raise ValueError(
                "'ttbi' (train-track-bridge interaction) is not available in this version of eurocheck; "
                "use moving-force or moving-force+additional-damping"
            )
        return value

    @field_validator("models")
    @classmethod
    def _unique(cls, value: list[str]) -> list[str]:
        if len(set(value)) != len(value):
            raise ValueError("models lists a model twice")
        return value


class RulesChoice(Strict):
    """Rule set in effect: a national annex overlay and the user's own overlay files."""

    annex: str | None = Field(
        None, description="overlay name in rules/annexes/ (file name without .yaml)"
    )
    overlays: list[str] = Field(
        [], description="paths of your own overlay files (relative to the case file)"
    )


class Case(Strict):
    """One railway bridge, its track and the line: everything ``eurocheck CASE.yaml`` needs."""

    name: str = Field(..., min_length=1, description="project / bridge name shown in the report")
    description: str = Field("", description="free text for the report")
    bridge: Bridge
    line: Line
    analysis: Analysis = Field(default_factory=Analysis)
    rules: RulesChoice = Field(default_factory=RulesChoice)

    @model_validator(mode="after")
    def _hslm_b_given(self) -> Case:
        wants_b = any(t.strip().upper() == "HSLM-B" for t in self.analysis.trains)
        if wants_b and self.analysis.hslm_b is None:
            raise ValueError(
                "analysis.trains asks for HSLM-B but analysis.hslm_b is missing: give {N: .., d: ..} "
                "read from EN 1991-2 Figure 6.14 (its values are not publicly confirmed, so eurocheck "
                "does not ship them)"
            )
        return self


# --------------------------------------------------------------------------- errors


@dataclass(frozen=True)
class Problem:
    """One problem in a case file."""

    file: str
    line: int | None
    path: str
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        return f"{where}: {self.path}: {self.message}" if self.path else f"{where}: {self.message}"


class CaseError(Exception):
    """The case file is invalid; ``problems`` lists every problem found."""

    def __init__(self, problems: list[Problem]):
        self.problems = problems
        super().__init__("\n".join(str(p) for p in problems))


# --------------------------------------------------------------------------- loading


def _yaml() -> YAML:
    y = YAML(typ="rt")
    y.allow_duplicate_keys = False
    return y


def read_input(path: str | Path, what: str = "case file") -> bytes:
    """The bytes of an input file, or :class:`CaseError` if it is missing, a folder or unreadable."""
    path = Path(path)
    name = str(path)
    if not path.exists():
        raise CaseError([Problem(name, None, "", "no such file")])
    if path.is_dir():
        raise CaseError([Problem(name, None, "", f"is a folder, expected a {what} (.yaml)")])
    try:
        with path.open("rb") as fh:
            data = fh.read(MAX_FILE_BYTES + 1)  # never more than the limit into memory
    except OSError as exc:
        raise CaseError([Problem(name, None, "", f"cannot be read: {exc.strerror}")]) from None
    if len(data) > MAX_FILE_BYTES:  # (a device or pipe has no size: say "more than")
        raise CaseError([_too_large(name, max(path.stat().st_size, len(data)), what)])
    return data


def _too_large(name: str, size: int, what: str = "case file") -> Problem:
    given, limit = _size_text(size), _size_text(MAX_FILE_BYTES)
    if size == MAX_FILE_BYTES + 1:
        given = f"more than {limit}"
    elif given == limit:
        given = f"{size} bytes"
    article = "an" if what[:1] in "aeiou" else "a"
    return Problem(
        name,
        None,
        "",
        f"is {given}; {article} {what} may have at most {limit} (MAX_FILE_BYTES): is it the "
        "right file?",
    )


def _size_text(size: int) -> str:
    if size >= 1024 * 1024:
        return f"{size / 1024 / 1024:.3g} MiB"
    if size >= 1024:
        return f"{size / 1024:.3g} KiB"
    return f"{size} bytes"


def load_case(path: str | Path) -> Case:
    """Read and validate a case file, including what it refers to (trains, rules, overlays).

    Raises
    ------
    CaseError
        For a missing, unreadable, empty, binary, too large or malformed file, or invalid
        content; the message lists every problem as ``file:line: key.path: message``.
    """
    path = Path(path)
    return parse_case_text(read_input(path), str(path), base_dir=path.parent)


def parse_case_text(
    data: bytes | str,
    name: str = "<case>",
    *,
    base_dir: str | Path | None = None,
    references: bool = True,
) -> Case:
    """Validate case-file text (bytes or str); ``name`` is used in messages.

    With ``references`` (the default) the checks of :mod:`eurocheck.case_checks` run as well:
    train names and files, the annex and overlay files (relative paths from ``base_dir``, default
    the working folder), the speed range and the model size. Every problem, of the schema and of
    these checks, is reported in one :class:`CaseError`.
    """
    tree = _parse_yaml(data, name)
    plain = _plain(tree)
    case: Case | None = None
    problems: list[Problem] = []
    try:
        case = Case.model_validate(plain)
    except ValidationError as exc:
        problems = _problems(exc, tree, name)
    if references:
        from eurocheck.case_checks import reference_problems

        problems += reference_problems(
            plain, tree, name, Path(base_dir) if base_dir is not None else Path.cwd()
        )
    if problems:
        unique = list(dict.fromkeys(problems))
        raise CaseError(sorted(unique, key=lambda p: (p.file != name, p.line or 0, p.path)))
    assert case is not None
    return case


def read_tree(data: bytes | str, name: str) -> CommentedMap:
    """The YAML tree (with line numbers) of a case file, checked to be a mapping."""
    return _parse_yaml(data, name)


def _parse_yaml(data: bytes | str, name: str) -> CommentedMap:
    if len(data) > MAX_FILE_BYTES:
        raise CaseError([_too_large(name, len(data))])
    if isinstance(data, bytes):
        if b"\x00" in data:
            raise CaseError(
                [Problem(name, None, "", "is a binary file, expected a YAML text file")]
            )
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise CaseError(
                [
                    Problem(
                        name,
                        None,
                        "",
                        f"is not UTF-8 text (byte {exc.start}), expected a YAML text file",
                    )
                ]
            ) from None
    else:
        text = data
    if not text.strip() or all(
        not ln.strip() or ln.lstrip().startswith("#") for ln in text.splitlines()
    ):
        raise CaseError(
            [Problem(name, None, "", "is empty; `eurocheck init` writes a commented example")]
        )
    try:
        with warnings.catch_warnings():  # e.g. a reused anchor: harmless, and not for stderr
            warnings.simplefilter("ignore")
            tree = _yaml().load(text)
    except RecursionError:
        raise CaseError(
            [
                Problem(
                    name,
                    None,
                    "",
                    "is nested too deeply (lists or mappings hundreds of levels inside each "
                    "other), expected a case file",
                )
            ]
        ) from None
    except Exception as exc:  # ruamel raises many error types; all carry a problem mark
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        line = mark.line + 1 if mark is not None else None
        what = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise CaseError([Problem(name, line, "", f"malformed YAML: {what}")]) from None
    if not isinstance(tree, CommentedMap):
        raise CaseError(
            [
                Problem(
                    name,
                    1,
                    "",
                    f"expected a mapping of keys (name:, bridge:, ...), found {_kind(tree)}",
                )
            ]
        )
    problems = tree_problems(tree, name)
    if problems:
        raise CaseError(problems)
    return tree


def _kind(node: Any) -> str:
    """What a YAML node is, in the user's words (not ruamel's class names)."""
    if isinstance(node, dict):
        return "a mapping"
    if isinstance(node, list):
        return "a list"
    if node is None:
        return "nothing (null)"
    if isinstance(node, str):
        return f"the text {str(node)[:40]!r}"
    return f"the single value {node!r}"


def tree_problems(tree: Any, name: str, what: str = "document") -> list[Problem]:
    """Problems of size of a YAML tree: more than :data:`MAX_NODES` values once aliases are
    expanded (an alias bomb), or a text longer than :data:`MAX_STRING_CHARS`.

    Walks the tree without expanding it (each alias is counted each time it is used, as a
    conversion would expand it) and stops at the first value over the budget, so it takes
    at most :data:`MAX_NODES` steps.
    """
    problems: list[Problem] = []
    count = 0
    # (node, its line, its dotted path, the line of the top-level key it is under)
    stack: list[tuple[Any, int | None, str, int | None]] = [(tree, 1, "", 1)]
    while stack:
        node, line, path, top = stack.pop()
        count += 1
        if count > MAX_NODES:
            return [
                Problem(
                    name,
                    top,
                    path,
                    f"the {what} holds more than {MAX_NODES} values once its YAML aliases (*name) "
                    "are expanded (MAX_NODES); write the values out or use fewer aliases",
                )
            ]
        if isinstance(node, dict):
            lc = getattr(node, "lc", None)
            for key, value in reversed(list(node.items())):
                where = f"{path}.{key}" if path else str(key)
                kline = _lc_line(lc, key, line)
                if isinstance(key, str) and len(key) > MAX_STRING_CHARS:
                    problems.append(_long_text(name, kline, path, "a key", len(key)))
                    continue
                stack.append((value, kline, where, top if path else kline))
        elif isinstance(node, list):
            lc = getattr(node, "lc", None)
            for i in reversed(range(len(node))):
                stack.append((node[i], _lc_line(lc, i, line), f"{path}[{i}]", top))
        elif isinstance(node, str) and len(node) > MAX_STRING_CHARS:
            problems.append(_long_text(name, line, path, "a text", len(node)))
    return problems


def _lc_line(lc: Any, key: Any, default: int | None) -> int | None:
    try:
        entry = lc.data[key]
    except (AttributeError, KeyError, IndexError, TypeError):
        return default
    line = entry[2] if len(entry) > 2 and entry[2] is not None else entry[0]
    return int(line) + 1


def _long_text(name: str, line: int | None, path: str, what: str, n: int) -> Problem:
    return Problem(
        name,
        line,
        path,
        f"{what} of {n} characters; at most {MAX_STRING_CHARS} are allowed (MAX_STRING_CHARS)",
    )


def _plain(node: Any) -> Any:
    if isinstance(node, dict):
        return {str(k): _plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    if hasattr(node, "__float__") and type(node).__name__ == "ScalarFloat":
        return float(node)
    if type(node).__name__ in ("ScalarInt", "HexInt", "OctalInt", "BinaryInt"):
        return int(node)
    if type(node).__name__ == "ScalarBoolean":
        return bool(node)
    if hasattr(node, "isoformat"):  # YAML dates/times: keep as text
        return str(node)
    if isinstance(node, str):
        return str(node)
    return node


def _line_of(tree: Any, loc: tuple[Any, ...]) -> int | None:
    """Line (1-based) of the deepest node of ``loc`` present in the YAML tree."""
    node, line = tree, None
    for part in loc:
        if isinstance(node, CommentedMap) and part in node:
            kl, _, vl, _ = node.lc.data[part]
            line = (vl if vl is not None else kl) + 1
            node = node[part]
        elif isinstance(node, CommentedSeq) and isinstance(part, int) and 0 <= part < len(node):
            line = node.lc.data[part][0] + 1
            node = node[part]
        else:
            break
    if line is None and isinstance(tree, CommentedMap):
        line = 1
    return line


def _key_line(tree: Any, loc: tuple[Any, ...]) -> int | None:
    """Line of the *key* at ``loc`` (for unknown keys)."""
    parent = tree
    for part in loc[:-1]:
        try:
            parent = parent[part]
        except (KeyError, IndexError, TypeError):
            return _line_of(tree, loc)
    if isinstance(parent, CommentedMap) and loc and loc[-1] in parent:
        return parent.lc.data[loc[-1]][0] + 1
    return _line_of(tree, loc)


def _model_at(loc: tuple[Any, ...]) -> type[BaseModel] | None:
    """The pydantic model that owns the mapping at ``loc`` (for did-you-mean hints)."""
    model: Any = Case
    for part in loc:
        if isinstance(part, int):
            continue
        if (
            not (isinstance(model, type) and issubclass(model, BaseModel))
            or part not in model.model_fields
        ):
            return None
        model = _first_model(model.model_fields[part].annotation)
    return model if isinstance(model, type) and issubclass(model, BaseModel) else None


def _first_model(annotation: Any) -> Any:
    for arg in _walk_annotation(annotation):
        if isinstance(arg, type) and issubclass(arg, BaseModel):
            return arg
    return None


def _walk_annotation(annotation: Any) -> Iterator[Any]:
    yield annotation
    origin = typing.get_origin(annotation)
    if origin in (Union, types.UnionType, list, typing.Annotated) or origin is not None:
        for arg in typing.get_args(annotation):
            yield from _walk_annotation(arg)


def _dotted(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


_MISSING = object()
_PYDANTIC_TAG = re.compile(r"^(float|int|str|bool|[a-z-]+\[.*\]|function-[a-z]+|[A-Z][A-Za-z]+)$")


def _clean_loc(loc: tuple[Any, ...], tree: Any) -> tuple[Any, ...]:
    """Drop pydantic's union-branch tags (``float``, ``list[...]``, ``function-before[...]``,
    model names) from an error location; a part that is a key of the YAML file is kept."""
    keep: list[Any] = []
    node = tree
    for part in loc:
        key = (
            next((k for k in node if str(k) == part), _MISSING)
            if isinstance(node, dict)
            else _MISSING
        )
        if (
            key is _MISSING
            and isinstance(node, list)
            and isinstance(part, int)
            and 0 <= part < len(node)
        ):
            key = part
        if key is not _MISSING:
            node = node[key]
            keep.append(part)
        elif isinstance(part, str) and _PYDANTIC_TAG.match(part):
            continue
        else:
            node = None
            keep.append(part)
    return tuple(keep)


def _problems(exc: ValidationError, tree: Any, name: str) -> list[Problem]:
    grouped: dict[tuple[Any, ...], list[dict[str, Any]]] = {}
    for err in exc.errors(include_url=False):
        loc = _clean_loc(tuple(err["loc"]), tree)
        grouped.setdefault(loc, []).append(err)
    problems = []
    for loc, errs in grouped.items():
        problems.append(_one_problem(loc, errs, tree, name))
    problems.sort(key=lambda p: (p.line or 0, p.path))
    # drop exact duplicates (unions report one error per branch)
    seen, unique = set(), []
    for p in problems:
        if (p.line, p.path, p.message) not in seen:
            seen.add((p.line, p.path, p.message))
            unique.append(p)
    return unique


def _one_problem(loc: tuple[Any, ...], errs: list[dict[str, Any]], tree: Any, name: str) -> Problem:
    types_ = {e["type"] for e in errs}
    path = _dotted(loc)
    if not loc:  # a problem of the document as a whole
        msgs = (e["msg"].removeprefix("Value error, ") for e in errs)
        return Problem(name, 1, "", "; ".join(dict.fromkeys(msgs)))
    if "extra_forbidden" in types_:
        key = str(loc[-1])
        owner = _model_at(loc[:-1])
        options = list(owner.model_fields) if owner else []
        near = difflib.get_close_matches(key, options, n=1, cutoff=0.5)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        allowed = f" (allowed: {', '.join(options)})" if options else ""
        return Problem(name, _key_line(tree, loc), path, f"unknown key {key!r}{hint}{allowed}")
    if "missing" in types_:
        owner = _model_at(loc[:-1])
        desc = ""
        if owner and loc and loc[-1] in owner.model_fields:
            d = owner.model_fields[loc[-1]].description
            desc = f" ({d})" if d else ""
        line = _key_line(tree, loc[:-1]) if loc[:-1] else 1
        return Problem(name, line, path, f"required key is missing{desc}")
    # prefer the most specific message: a value error (units, consistency) over union noise
    value_errs = [e for e in errs if e["type"] in ("value_error", "assertion_error")]
    specific = [e for e in errs if e["type"] not in _UNION_NOISE]
    non_literal = [e for e in errs if e["type"] != "literal_error"]
    chosen = value_errs or specific or non_literal or errs
    messages = []
    for e in chosen:
        msg = e["msg"]
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, ") :]
        if e["type"] in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
            msg = _bound_message(e, loc)
        elif e["type"] == "literal_error":
            msg = (
                f"{e.get('input')!r} is not allowed: {msg.replace('Input should be ', 'expected ')}"
            )
        elif e["type"] in _TYPE_WORDS or e["type"] in _LENGTH_TYPES:
            msg = _type_message(e, loc)
        messages.append(msg)
    msg = "; ".join(dict.fromkeys(messages))
    got = errs[0].get("input")
    if (
        got is not None
        and not isinstance(got, dict | list)
        and repr(got) not in msg
        and str(got) not in msg
    ):
        msg = f"{msg} (got {got!r})"
    line = _key_line(tree, loc) if isinstance(_node_at(tree, loc), dict) else _line_of(tree, loc)
    return Problem(name, line, path, msg)


#: Errors of the branches of a union that did not match the value's kind (``5 t/m`` for
#: ``quantity | list[quantity]`` also fails as a list): dropped when a more specific one exists.
_UNION_NOISE = {
    "list_type",
    "dict_type",
    "model_type",
    "model_attributes_type",
    "float_type",
    "float_parsing",
    "string_type",
    "bool_type",
    "bool_parsing",
    "int_type",
    "int_parsing",
    "literal_error",
    "is_instance_of",
}
#: pydantic's type errors in the case file's words.
_TYPE_WORDS = {
    "list_type": "expected a list, e.g. [a, b]",
    "dict_type": "expected a mapping of keys",
    "model_type": "expected a mapping of keys",
    "model_attributes_type": "expected a mapping of keys",
    "string_type": "expected a text",
    "bool_type": "expected true or false",
    "bool_parsing": "expected true or false",
    "int_type": "expected a whole number",
    "int_parsing": "expected a whole number",
    "int_from_float": "expected a whole number",
    "float_type": "expected a number",
    "float_parsing": "expected a number",
}
_LENGTH_TYPES = {"too_short", "too_long", "string_too_short", "string_too_long"}
#: Why a list has a maximum length (named after the limit).
_LENGTH_LIMITS = {"spans": "MAX_SPANS: the model size, run time and memory grow with the spans"}


def _type_message(err: dict[str, Any], loc: tuple[Any, ...]) -> str:
    kind, ctx, got = err["type"], err.get("ctx") or {}, err.get("input")
    if kind in _TYPE_WORDS:
        msg = _TYPE_WORDS[kind]
        if msg == "expected a mapping of keys":
            owner = _model_at(loc)
            if owner is not None:
                msg += f" ({', '.join(owner.model_fields)})"
        if isinstance(got, dict | list):  # a scalar is quoted by the caller
            msg += f", got {_kind(got)}"
        return msg
    field = next((p for p in reversed(loc) if isinstance(p, str)), "")
    if kind == "too_short":
        n = ctx.get("min_length")
        return f"give at least {n} value{'s' if n != 1 else ''}, got {ctx.get('actual_length')}"
    if kind == "too_long":
        why = f" ({_LENGTH_LIMITS[field]})" if field in _LENGTH_LIMITS else ""
        return f"at most {ctx.get('max_length')} values are allowed{why}, got {ctx.get('actual_length')}"
    if kind == "string_too_short":
        n = ctx.get("min_length")
        return "must not be empty" if n == 1 else f"give at least {n} characters"
    return f"at most {ctx.get('max_length')} characters are allowed"


def _node_at(tree: Any, loc: tuple[Any, ...]) -> Any:
    node = tree
    for part in loc:
        try:
            node = node[part]
        except (KeyError, IndexError, TypeError):
            return None
    return node


def _bound_message(err: dict[str, Any], loc: tuple[Any, ...]) -> str:
    ctx = err.get("ctx", {})
    value = err.get("input")
    words = {
        "greater_than": ("greater than", "gt"),
        "greater_than_equal": ("at least", "ge"),
        "less_than": ("less than", "lt"),
        "less_than_equal": ("at most", "le"),
    }[err["type"]]
    bound = ctx.get(words[1])
    field = next((p for p in reversed(loc) if isinstance(p, str)), "")
    if field == "damping" and err["type"] == "less_than":
        return (
            f"a damping ratio must be less than 100 % (write '1 %' for one percent; got {value!r})"
        )
    unit = _si_unit_at(loc)
    unit = "" if unit in ("", "-") else f" {unit}"
    return f"must be {words[0]} {bound}{unit}, got {value!r}"


# --------------------------------------------------------------------------- echo


def case_input_table(case: Case, data: bytes | str, name: str = "<case>") -> list[dict[str, Any]]:
    """Every leaf value of the case file as written (with its line) and as used (SI)."""
    tree = read_tree(data, name)
    used = case.model_dump(mode="json")
    rows: list[dict[str, Any]] = []

    def visit(node: Any, loc: tuple[Any, ...]) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                visit(v, (*loc, str(k)))
            return
        if isinstance(node, list) and not any(isinstance(v, dict | list) for v in node):
            rows.append(_row(loc, node))
            return
        if isinstance(node, list):
            for i, v in enumerate(node):
                visit(v, (*loc, i))
            return
        rows.append(_row(loc, node))

    def _row(loc: tuple[Any, ...], written: Any) -> dict[str, Any]:
        value: Any = used
        for part in loc:
            try:
                value = value[part]
            except (KeyError, IndexError, TypeError):
                value = None
                break
        return {
            "key": _dotted(loc),
            "written": _text(written),
            "used": _text(value),
            "unit": _si_unit_at(loc),
            "line": _line_of(tree, loc),
        }

    visit(tree, ())
    return rows


def _text(value: Any) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_text(v) for v in value) + "]"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _si_unit_at(loc: tuple[Any, ...]) -> str:
    keys = [i for i, p in enumerate(loc) if isinstance(p, str)]
    if not keys:
        return ""
    owner, key = _model_at(loc[: keys[-1]]), loc[keys[-1]]
    if owner is None or key not in owner.model_fields:
        return ""
    field = owner.model_fields[key]
    if isinstance(field.json_schema_extra, dict) and "si_unit" in field.json_schema_extra:
        return field.json_schema_extra["si_unit"] or "-"
    for arg in _walk_annotation(field.annotation):
        for meta in getattr(arg, "__metadata__", ()):
            extra = getattr(meta, "json_schema_extra", None)
            if isinstance(extra, dict) and "si_unit" in extra:
                return extra["si_unit"] or "-"
    return ""
