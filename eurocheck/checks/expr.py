"""A small, safe evaluator for the closed-form clause formulas written in ``rules/``.

Only arithmetic, comparisons, conditional expressions (``a if c else b``) and a few math
functions are allowed; no attribute access, no subscripts, no names other than the inputs.
The formula text is kept so the report can print what it used.
"""

from __future__ import annotations

import ast
import math
import operator
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["FormulaError", "compile_formula", "evaluate"]

_FUNCTIONS = {
    "sqrt": math.sqrt,
    "exp": math.exp,
    "log": math.log,
    "log10": math.log10,
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "abs": abs,
    "min": min,
    "max": max,
}
_CONSTANTS = {"pi": math.pi, "e": math.e}
_BINOPS = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
    ast.Mod: operator.mod,
}
_UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos, ast.Not: operator.not_}
_COMPARE = {
    ast.Lt: operator.lt,
    ast.LtE: operator.le,
    ast.Gt: operator.gt,
    ast.GtE: operator.ge,
    ast.Eq: operator.eq,
    ast.NotEq: operator.ne,
}


class FormulaError(ValueError):
    """A formula that uses something the evaluator does not allow, or fails to evaluate."""


def compile_formula(text: str) -> ast.Expression:
    """Parse ``text`` and reject any construct outside the allowed subset."""
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as exc:
        raise FormulaError(f"formula {text!r} is not valid: {exc.msg}") from None
    for node in ast.walk(tree):
        ok = (
            isinstance(
                node,
                ast.Expression
                | ast.BinOp
                | ast.UnaryOp
                | ast.Constant
                | ast.Name
                | ast.Load
                | ast.Call
                | ast.Compare
                | ast.IfExp
                | ast.BoolOp
                | ast.And
                | ast.Or,
            )
            or type(node) in _BINOPS
            or type(node) in _UNARY
            or type(node) in _COMPARE
        )
        if not ok:
            raise FormulaError(f"formula {text!r} uses {type(node).__name__}, which is not allowed")
        if isinstance(node, ast.Constant) and not isinstance(node.value, int | float):
            raise FormulaError(f"formula {text!r} has a non-numeric constant {node.value!r}")
        if isinstance(node, ast.Call):
            if (
                not isinstance(node.func, ast.Name)
                or node.func.id not in _FUNCTIONS
                or node.keywords
            ):
                raise FormulaError(f"formula {text!r} calls a function that is not allowed")
    return tree


def names(tree: ast.Expression) -> set[str]:
    """The input names a compiled formula refers to (functions and constants excluded)."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and node.id not in _FUNCTIONS and node.id not in _CONSTANTS:
            out.add(node.id)
    return out


def evaluate(tree: ast.Expression | str, variables: Mapping[str, Any]) -> Any:
    """Evaluate a formula for the given variables and return a float (an array of floats when
    the variables are numpy arrays and the formula is arithmetic; a condition on arrays raises
    :class:`FormulaError`)."""
    if isinstance(tree, str):
        tree = compile_formula(tree)

    def ev(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, ast.Name):
            if node.id in variables:
                return variables[node.id]
            if node.id in _CONSTANTS:
                return _CONSTANTS[node.id]
            raise FormulaError(f"formula needs {node.id!r}, which was not given")
        if isinstance(node, ast.BinOp):
            return _BINOPS[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp):
            return _UNARY[type(node.op)](ev(node.operand))
        if isinstance(node, ast.Compare):
            left = ev(node.left)
            for op, comp in zip(node.ops, node.comparators, strict=True):
                right = ev(comp)
                if not _COMPARE[type(op)](left, right):
                    return False
                left = right
            return True
        if isinstance(node, ast.IfExp):
            return ev(node.body) if ev(node.test) else ev(node.orelse)
        if isinstance(node, ast.BoolOp):
            vals = [ev(v) for v in node.values]
            return all(vals) if isinstance(node.op, ast.And) else any(vals)
        if isinstance(node, ast.Call):
            return _FUNCTIONS[node.func.id](*[ev(a) for a in node.args])
        raise FormulaError(f"unsupported node {type(node).__name__}")  # pragma: no cover

    try:
        out = ev(tree)
        # arithmetic over numpy arrays (whole envelope columns) stays an array
        return out.astype(float) if isinstance(out, np.ndarray) else float(out)
    except (ZeroDivisionError, OverflowError, ValueError, TypeError) as exc:
        if isinstance(exc, FormulaError):
            raise
        raise FormulaError(f"formula failed for {dict(variables)}: {exc}") from None
