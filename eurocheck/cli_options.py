"""Command-line pieces shared by ``eurocheck CASE`` and ``eurocheck study``: options, progress bar."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity where the system tells it)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def output_options(
    default_out: str, jobs_help: str, quiet_help: str, all_cores: bool = False
) -> Callable[[Any], Any]:
    """``--out DIR``, ``--jobs/-j N`` and ``--quiet/-q``, with the command's own help texts.

    With ``all_cores`` the default of ``--jobs`` is every core available, else 1.
    """

    def decorate(fn: Any) -> Any:
        fn = click.option("--quiet", "-q", is_flag=True, help=quiet_help)(fn)
        fn = click.option(
            "--jobs",
            "-j",
            type=click.IntRange(1, 1024),
            default=available_cores if all_cores else 1,
            show_default="all cores" if all_cores else True,
            help=jobs_help,
        )(fn)
        fn = click.option(
            "--out",
            "out",
            type=click.Path(path_type=Path),
            help=f"output folder (default: {default_out})",
        )(fn)
        return fn

    return decorate


class ProgressBar:
    """A rich progress bar on stderr, one line per task (silent with ``--quiet``).

    Used as ``with ProgressBar(console, quiet, "passages", delay_s=1.0) as bar:``; ``bar`` is
    None when quiet, else ``bar.update(task, done, total)``. With ``delay_s`` the bar appears
    only once a run has lasted that long and is less than half done.
    """

    def __init__(self, console: Any, quiet: bool, unit: str, delay_s: float = 0.0):
        import time

        self.console, self.quiet, self.unit, self.delay_s = console, quiet, unit, delay_s
        self.bar: Any = None
        self.tasks: dict[str, int] = {}
        self.t0 = time.perf_counter()

    def __enter__(self) -> ProgressBar | None:
        return None if self.quiet else self

    def update(self, task: str, done: int, total: int) -> None:
        if self.bar is None:
            import time

            if time.perf_counter() - self.t0 < self.delay_s and done < total * 0.5:
                return
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeRemainingColumn,
            )

            self.bar = Progress(
                TextColumn("{task.description}"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn(self.unit),
                TimeRemainingColumn(),
                console=self.console,
                transient=True,
            )
            self.bar.start()
        if task not in self.tasks:
            self.tasks[task] = self.bar.add_task(task, total=total)
        self.bar.update(self.tasks[task], completed=done, total=total)

    def __exit__(self, *exc: object) -> None:
        if self.bar is not None:
            self.bar.stop()
