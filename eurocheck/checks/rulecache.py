"""The parsed rule files, kept between commands in the user's cache folder.

Parsing the shipped rule files (round-trip YAML, so that every rule keeps its line for the
report's provenance) takes 0.15 s of every command; reading them back from a pickle takes
2 ms. An entry is found by a SHA-256 over everything the parse depends on: the rule files'
names and bytes, the source of the modules that parse them and whose objects are stored
(:mod:`eurocheck.checks.rulefile`, :mod:`eurocheck.checks.ruleset`,
:mod:`eurocheck.checks.expr`), and the versions of Python, ruamel.yaml and pint (units are
converted as rules are parsed). Change any of them and the key changes: an entry is never
stale, only unused.

The folder is ``$XDG_CACHE_HOME/eurocheck`` (default ``~/.cache/eurocheck``), as numba and pint
keep theirs; ``EUROCHECK_CACHE_DIR`` names another, and ``EUROCHECK_CACHE_DIR=off`` turns the
cache off. Without a writable folder, or with an unreadable entry, the files are parsed as
before: the cache only ever saves time.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import sys
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TypeVar

__all__ = ["cache_folder", "cached", "parse_key"]

T = TypeVar("T")

#: Bumped when the layout of an entry changes.
_FORMAT = b"eurocheck rule cache 1"
_PARSER_MODULES = ("rulefile.py", "ruleset.py", "expr.py")


def cache_folder() -> Path | None:
    """The folder of the cache, None when it is turned off."""
    given = os.environ.get("EUROCHECK_CACHE_DIR", "")
    if given.lower() == "off":
        return None
    if given:
        return Path(given)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "eurocheck"


def parse_key(files: Sequence[Path]) -> str:
    """SHA-256 of everything the parse of ``files`` depends on (module docstring)."""
    import pint
    import ruamel.yaml

    h = hashlib.sha256(_FORMAT)
    for part in (sys.version, ruamel.yaml.__version__, pint.__version__):
        h.update(part.encode() + b"\0")
    here = Path(__file__).resolve().parent
    for path in [here / name for name in _PARSER_MODULES] + list(files):
        data = path.read_bytes()
        h.update(path.name.encode() + b"\0" + str(len(data)).encode() + b"\0" + data)
    return h.hexdigest()


def cached(files: Sequence[Path], parse: Callable[[], T]) -> T:
    """``parse()``, or what it returned before for the same ``files`` (and parser)."""
    folder = cache_folder()
    if folder is None:
        return parse()
    entry = folder / f"rules-{parse_key(files)[:40]}.pickle"
    try:
        with entry.open("rb") as fh:
            return pickle.load(fh)
    except Exception:  # absent, unreadable or from elsewhere: parse anew
        pass
    value = parse()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".rules-", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as fh:
                pickle.dump(value, fh, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(tmp, entry)  # atomic: a concurrent reader sees the old or the new entry
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
    except OSError:  # a read-only or full disk: run without the cache
        pass
    return value
