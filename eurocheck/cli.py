"""The ``eurocheck`` command: parse, call the library, print, exit status.

Exit status: 0 every assessed check passes, 1 at least one check fails, 2 invalid input or the
run could not complete (message on stderr, nothing half-written).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import sys
import time
from pathlib import Path
from typing import NoReturn

import click

from eurocheck import IMPORTED_AT, __version__
from eurocheck import OUTPUT_FORMATS as FORMATS
from eurocheck.cli_options import ProgressBar, output_options

EXAMPLE = """\b
Example:
  eurocheck init bridge.yaml        # write a commented example case
  eurocheck bridge.yaml             # analyse it; outputs in bridge-results/
  eurocheck bridge.yaml --out out --jobs 2 --format pdf,json
  eurocheck rules --annex example-na  # the rules in effect, with provenance
  eurocheck study examples/study-additional-damping.yaml --jobs 2   # a parametric study
"""

STATUS_STYLE = {
    "pass": "green",
    "fail": "bold red",
    "not-assessed": "yellow",
    "not-applicable": "dim",
    "info": "cyan",
}


class _DefaultToRun(click.Group):
    """``eurocheck CASE.yaml`` runs a case; ``eurocheck init|schema|rules`` are subcommands."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        if args and args[0] not in self.commands and not args[0].startswith("-"):
            args = ["run", *args]
        elif args and args[0].startswith("-") and args[0] not in ("--help", "-h", "--version"):
            args = ["run", *args]
        return super().parse_args(ctx, args)


@click.group(
    cls=_DefaultToRun, help=f"Dynamic analysis of railway bridges to the Eurocodes.\n\n{EXAMPLE}"
)
@click.version_option(__version__, prog_name="eurocheck")
def main() -> None:
    pass


@main.command(
    "run", help=f"Analyse CASE (a bridge.yaml) and write the report and results.\n\n{EXAMPLE}"
)
@click.argument("case", type=click.Path(path_type=Path))
@output_options(
    "CASE-results/",
    "threads the speeds are shared among (results identical for any number)",
    "no progress bar or summary",
    all_cores=True,
)
@click.option(
    "--format",
    "formats",
    default="pdf,html,json,csv",
    show_default=True,
    help="comma-separated outputs among pdf, html, json, csv",
)
@click.option(
    "--timings",
    is_flag=True,
    help="print where the time went (import, case + rules, model, solve, checks, results, "
    "outputs, and the report's phases: each figure, HTML, PDF steps) as a JSON line on stderr",
)
def run_cmd(
    case: Path, out: Path | None, jobs: int, quiet: bool, formats: str, timings: bool
) -> None:
    from rich.console import Console

    from eurocheck.case import CaseError, load_case

    err = Console(stderr=True, highlight=False, width=None if sys.stderr.isatty() else 150)
    wanted = [f.strip().lower() for f in formats.split(",") if f.strip()]
    bad = [f for f in wanted if f not in FORMATS]
    if bad or not wanted:
        err.print(
            f"eurocheck: --format: unknown {', '.join(bad) or '(empty)'}; choose among {', '.join(FORMATS)}"
        )
        sys.exit(2)
    start = time.perf_counter()
    from eurocheck.outdir import OutputFolderError

    try:
        t_load = time.perf_counter()
        loaded = load_case(case)  # answer bad input at once, before the solvers are imported
        t_load = time.perf_counter() - t_load
        from eurocheck.pipeline import StepClock, check_out_dir, run_case, write_outputs

        t_imported = time.perf_counter()
        # never start an analysis whose outputs cannot land
        out_dir = check_out_dir(case, out, wanted)
        with ProgressBar(err, quiet, "passages", delay_s=1.0) as bar:
            run = run_case(case, case=loaded, jobs=jobs, progress=bar.update if bar else None)
        t_outputs = time.perf_counter()
        phases = StepClock()
        with _report_phases(phases if timings else None, wanted):
            written = write_outputs(run, out_dir, wanted)
        if timings:
            split = {"import": t_imported - IMPORTED_AT - t_load, **run.timings}
            split["case + rules"] = split.get("case + rules", 0.0) + t_load
            split["outputs"] = time.perf_counter() - t_outputs
            split.update(phases.seconds)  # within outputs: "report: figures", ...
            split["total"] = time.perf_counter() - IMPORTED_AT
            err.print(
                "timings: " + json.dumps({k: round(v, 4) for k, v in split.items()}),
                markup=False,
                soft_wrap=True,
            )
    except OutputFolderError as exc:
        err.print(f"eurocheck: {exc}; nothing was written.", markup=False)
        _finish(2)
    except CaseError as exc:
        for problem in exc.problems:  # one line each, never wrapped: file:line: key: message
            err.print(str(problem), markup=False, soft_wrap=True)
        n = len(exc.problems)
        err.print(
            f"eurocheck: {n} problem{'s' if n > 1 else ''} in the case file; nothing was written."
        )
        _finish(2)
    except KeyboardInterrupt:  # not "a check fails" (1): the shell's code for an interrupt
        err.print("eurocheck: interrupted; nothing was written.", markup=False)
        sys.exit(130)
    except Exception as exc:
        if type(exc).__name__ == "RunError":  # raised on purpose: the message is for the user
            err.print(f"eurocheck: the run could not complete: {exc}", markup=False)
            sys.exit(2)
        if isinstance(exc, OSError):  # the environment (disk full, permissions), not the code
            err.print(f"eurocheck: the run could not complete: {exc}", markup=False)
            sys.exit(2)
        if "--debug" in sys.argv or _env_debug():
            raise
        _report_bug(err, exc)
        sys.exit(2)
    if not quiet:
        _summary(err, run, written, time.perf_counter() - start)
    _finish(run.exit_status)


def _report_phases(clock, formats: list[str]):
    """Record the report's phases into ``clock`` (``--timings``) when a report is written."""
    if clock is None or not any(f in ("pdf", "html") for f in formats):
        return contextlib.nullcontext()
    from eurocheck.report.timing import recording

    return recording(clock)


def _report_bug(console, exc: BaseException) -> None:
    """An exception eurocheck did not raise on purpose: its traceback and a line that says it is
    a bug (never the one-line answer to bad input), on stderr."""
    import traceback

    console.print(
        "".join(traceback.format_exception(type(exc), exc, exc.__traceback__)).rstrip(),
        markup=False,
        soft_wrap=True,
    )
    console.print(
        f"eurocheck: this is a bug in eurocheck ({type(exc).__name__}: {exc}); nothing was "
        "written. Please report it with the traceback above and the case file.",
        markup=False,
        soft_wrap=True,
    )


def _env_debug() -> bool:
    import os

    return bool(os.environ.get("EUROCHECK_DEBUG"))


def _summary(console, run, written, seconds: float) -> None:
    """One line per finding (failed first), the verdict, warnings and what was written."""
    from rich.table import Table

    checks = run.results.checks
    counts: dict[str, int] = {}
    for f in checks:
        counts[f.status] = counts.get(f.status, 0) + 1
    verdict = run.results.verdict
    style = {"pass": "bold green", "fail": "bold red", "incomplete": "bold yellow"}[verdict]
    table = Table(box=None, show_header=True, pad_edge=False, expand=False)
    table.add_column("status", no_wrap=True)
    table.add_column("clause", no_wrap=True, max_width=34, overflow="ellipsis")
    table.add_column("check", ratio=1, overflow="fold")
    table.add_column("value", no_wrap=True, justify="right")
    table.add_column("limit", no_wrap=True, justify="right")
    table.add_column("governing", no_wrap=True, max_width=36, overflow="ellipsis")
    order = {"fail": 0, "not-assessed": 1, "pass": 2, "info": 3, "not-applicable": 4}
    shown = [f for f in checks if f.status != "not-applicable"]  # counted below, in the report
    for f in sorted(shown, key=lambda f: order.get(f.status, 9)):
        g = f.governing
        speed = f"{g.speed_kmh:.0f} km/h" if g.speed_kmh is not None else None
        gov = ", ".join(str(x) for x in (g.train, speed) if x)
        table.add_row(
            f"[{STATUS_STYLE.get(f.status, '')}]{f.status}[/]",
            f"{_short_standard(f.standard)} {f.clause.split(',')[0]}",
            f.title,
            _fmt(f.value, f.unit),
            _fmt(f.limit, f.unit),
            gov,
        )
    console.print(table)
    tally = ", ".join(
        f"{n} {k}" for k, n in sorted(counts.items(), key=lambda kv: order.get(kv[0], 9))
    )
    console.print(f"[{style}]{run.case.name}: {verdict.upper()}[/] ({tally})")
    for w in run.warnings:
        console.print(f"[yellow]warning:[/] {w}")
    folder = written[0].parent if written else "?"
    console.print(
        f"wrote {', '.join(p.name for p in written)} to {folder}/ in {seconds:.1f} s", markup=False
    )


def _short_standard(standard: str) -> str:
    return standard.replace(" Annex A2", "")


def _fmt(value, unit: str) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""  # as results.json has it: null
    if isinstance(value, float):
        return f"{value:.4g} {unit}".strip()
    return f"{value} {unit}".strip()


@main.command("init", help="Write a commented example case file to PATH (default bridge.yaml).")
@click.argument("path", type=click.Path(path_type=Path), default=Path("bridge.yaml"))
@click.option("--force", is_flag=True, help="overwrite an existing file")
def init_cmd(path: Path, force: bool) -> None:
    from eurocheck.resources import data_dir

    if path.is_dir():
        click.echo(
            f"eurocheck: {path} is a folder; give the path of the case file to write", err=True
        )
        sys.exit(2)
    if path.exists() and not force:
        click.echo(f"eurocheck: {path} exists; use --force to overwrite", err=True)
        sys.exit(2)
    folder = path.parent
    if not folder.is_dir():
        click.echo(f"eurocheck: cannot write {path}: no folder {folder}", err=True)
        sys.exit(2)
    example = data_dir("templates") / "case-example.yaml"
    try:
        path.write_text(example.read_text(encoding="utf-8"), encoding="utf-8")
    except OSError as exc:
        click.echo(f"eurocheck: cannot write {path}: {exc.strerror or exc}", err=True)
        sys.exit(2)
    click.echo(f"wrote {path}; run it with: eurocheck {path}")


@main.command("schema", help="Print the JSON Schema of the case file (for editor completion).")
def schema_cmd() -> None:
    from eurocheck.case import Case

    schema = Case.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "eurocheck case file"
    click.echo(json.dumps(schema, indent=2, ensure_ascii=False))


@main.command("rules", help="List every rule in effect with its value, clause and provenance.")
@click.option("--annex", help="a national-annex overlay in rules/annexes/")
@click.option(
    "--case",
    "case_file",
    type=click.Path(path_type=Path),
    help="take annex and overlays from a case file",
)
@click.option("--json", "as_json", is_flag=True, help="print JSON instead of a table")
def rules_cmd(annex: str | None, case_file: Path | None, as_json: bool) -> None:
    from rich.console import Console

    from eurocheck.case import CaseError, load_case
    from eurocheck.checks import RuleError, load_ruleset
    from eurocheck.checks.listing import print_rules

    overlays: list[Path] = []
    try:
        if case_file is not None:
            case = load_case(case_file)
            annex = annex or case.rules.annex
            overlays = [(case_file.parent / p).resolve() for p in case.rules.overlays]
        rs = load_ruleset(annex=annex, overlays=overlays)
    except CaseError as exc:
        click.echo(str(exc), err=True)
        sys.exit(2)
    except (RuleError, FileNotFoundError, KeyError, ValueError) as exc:
        click.echo(f"eurocheck: {exc}", err=True)
        sys.exit(2)
    print_rules(rs, as_json, Console())


from eurocheck.study.cli import study_cmd  # noqa: E402  (the command module imports lazily)

main.add_command(study_cmd)


_EXIT_WITHOUT_TEARDOWN = False


def _finish(status: int) -> NoReturn:
    """End a completed run, or one refused before it started (bad input, 2), with ``status``.

    From the installed command (:func:`entry`), every output is written and closed by now (or
    none was), so the process ends at once (``os._exit`` after flushing the terminal streams):
    the interpreter's teardown of numpy, pandas, pint, scipy and numba objects takes 0.3–0.5 s
    and does nothing a user needs. In-process callers (tests, notebooks) get the usual
    ``SystemExit``."""
    if _EXIT_WITHOUT_TEARDOWN:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    sys.exit(status)


#: BLAS/OpenMP thread counts the command sets when the user has not: one. The work is many small
#: dense and banded solves (a 50-DOF banded factor took 0.26–0.43 s with OpenBLAS's default
#: threads on a loaded 2-core machine against 4 ms on one), the time marches are single-threaded
#: numba kernels, and the parallelism is ``--jobs`` (workers inherit the setting).
BLAS_THREADS_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def entry() -> None:
    """The console script ``eurocheck`` (and ``python -m eurocheck.cli``)."""
    global _EXIT_WITHOUT_TEARDOWN
    _EXIT_WITHOUT_TEARDOWN = True
    for var in BLAS_THREADS_ENV:  # before numpy is imported (the command imports it lazily)
        os.environ.setdefault(var, "1")
    main()


if __name__ == "__main__":  # pragma: no cover
    entry()
