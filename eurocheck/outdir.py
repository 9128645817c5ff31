"""Output folders: eurocheck only ever replaces files it wrote itself.

A folder eurocheck writes holds a marker file, :data:`MARKER`, that lists the files of that
run. A later run into the same folder replaces exactly those files and leaves anything else
the user put there alone. Any other existing folder is accepted only when it is empty; an
existing file, a folder holding the case file, or a folder of somebody else's files is refused
with :class:`OutputFolderError` *before* any analysis starts.

A folder written before markers existed is recognised when every entry in it is a file name
eurocheck writes (``report.pdf``, ``results.json``, …), so nothing else can be lost.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Iterable
from pathlib import Path

__all__ = [
    "MARKER",
    "OutputFolderError",
    "check_output_folder",
    "commit_output_folder",
    "mark_output_folder",
    "staging_folder",
]

#: The marker file in every output folder eurocheck writes.
MARKER = ".eurocheck-output"


class OutputFolderError(ValueError):
    """The output folder cannot be used without risking files eurocheck did not write."""


def _marker_files(folder: Path, kind: str) -> set[str] | None:
    """The file names the marker of ``folder`` lists, or None without a valid marker of ``kind``."""
    marker = folder / MARKER
    if not marker.is_file():
        return None
    try:
        data = json.loads(marker.read_text(encoding="utf-8"))
        files = data["files"]
        if data.get("kind", "case") != kind:
            return None
    except (OSError, ValueError, KeyError, TypeError):
        return None
    if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
        return None
    # plain names only: a marker never makes eurocheck touch anything outside the folder
    return {f for f in files if f and Path(f).name == f and f not in (".", "..")}


def check_output_folder(
    out_dir: str | Path,
    own_names: Iterable[str],
    *,
    protect: Iterable[str | Path] = (),
    option: str = "--out",
    kind: str = "case",
    legacy_requires: str | None = None,
) -> Path:
    """Refuse an output folder that a run could not write without losing the user's files.

    Parameters
    ----------
    out_dir
        The folder asked for.
    own_names
        The names eurocheck writes into such a folder (recognises a folder from before markers).
    protect
        Input files (the case file, a study file) that must not lie inside the folder.
    option
        How the user named the folder, for the message.
    kind
        ``case`` or ``study``: a folder of the other kind is not replaced.
    legacy_requires
        A name a folder from before markers must hold to be recognised (a study's ``store``:
        a lone ``study.yaml`` may well be the user's own).

    Returns
    -------
    Path
        The folder, resolved.

    Raises
    ------
    OutputFolderError
        An existing file, a folder holding a protected input, or a non-empty folder that
        eurocheck did not write.
    """
    shown = str(out_dir)
    folder = Path(out_dir).expanduser().resolve()
    if folder.exists() and not folder.is_dir():
        raise OutputFolderError(
            f"{option} {shown}: is an existing file, not a folder; choose a new or empty folder"
        )
    for p in protect:
        p = Path(p).expanduser().resolve()
        if folder == p.parent or folder in p.parents:
            raise OutputFolderError(
                f"{option} {shown}: the folder holds the input file {p.name}; "
                "choose a new or empty folder for the outputs"
            )
    if not folder.is_dir():
        return folder
    entries = {e.name for e in folder.iterdir()}
    if not entries or _marker_files(folder, kind) is not None:
        return folder
    legacy = legacy_requires is None or legacy_requires in entries
    if legacy and entries <= set(own_names):  # a folder eurocheck wrote before it left markers
        return folder
    others = sorted(entries - set(own_names))
    listed = ", ".join(others[:3]) + (", …" if len(others) > 3 else "")
    raise OutputFolderError(
        f"{option} {shown}: is a non-empty folder that eurocheck did not write (it holds {listed}); "
        "choose a new or empty folder, eurocheck never replaces files it did not write"
    )


def staging_folder(out_dir: Path) -> Path:
    """A new private folder beside ``out_dir`` to write a run's files into before they move."""
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}-", dir=out_dir.parent))
    umask = os.umask(0)
    os.umask(umask)
    tmp.chmod(0o777 & ~umask)  # mkdtemp makes it private; the output folder is an ordinary one
    return tmp


def mark_output_folder(folder: Path, names: Iterable[str], kind: str) -> None:
    """Write the marker that lists the files of ``kind`` eurocheck wrote into ``folder``."""
    (folder / MARKER).write_text(
        json.dumps({"written_by": "eurocheck", "kind": kind, "files": sorted(names)}, indent=1)
        + "\n",
        encoding="utf-8",
    )


def commit_output_folder(tmp: Path, out_dir: Path, own_names: Iterable[str]) -> list[Path]:
    """Move the files of ``tmp`` into ``out_dir`` and mark it; remove ``tmp``.

    A new folder is the renamed ``tmp`` (atomic). Into an existing one (checked again here
    with :func:`check_output_folder`), each new file replaces its namesake atomically, then the
    files the previous run listed and this one did not write are removed; nothing else is
    touched.

    Returns
    -------
    list of Path
        The files of this run, sorted by name (the marker not included).
    """
    names = sorted(p.name for p in tmp.iterdir() if p.name != MARKER)
    mark_output_folder(tmp, names, "case")
    if not out_dir.exists():
        tmp.rename(out_dir)
        return [out_dir / n for n in names]
    check_output_folder(out_dir, own_names)
    previous = _marker_files(out_dir, "case")
    if previous is None:  # an empty folder, or one written before markers
        previous = {e.name for e in out_dir.iterdir() if e.name in set(own_names)}
    for n in names:
        target = out_dir / n
        if target.is_dir() and not target.is_symlink():
            if n not in previous:
                raise OutputFolderError(f"{out_dir}: {n} is a folder eurocheck did not write")
            shutil.rmtree(target)
        os.replace(tmp / n, target)
    for n in sorted(previous - set(names)):
        stale = out_dir / n
        if stale.is_symlink() or stale.is_file():
            stale.unlink()
        elif stale.is_dir():
            shutil.rmtree(stale)
    os.replace(tmp / MARKER, out_dir / MARKER)
    shutil.rmtree(tmp, ignore_errors=True)
    return [out_dir / n for n in names]
