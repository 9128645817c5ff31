"""The figures drawn in worker processes, the PDF laid out meanwhile, and the report's phases.

The drawing may happen in forked processes (:mod:`eurocheck.report.drawing`) and WeasyPrint
fetches each figure by URL when it reaches it (:func:`eurocheck.report.render.figure_fetcher`):
neither may change a byte of the report, and an error in a figure must not be lost on the way.
"""

from __future__ import annotations

import json
import logging
import signal
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from eurocheck.pipeline import StepClock
from eurocheck.report import bridge_figures as BF
from eurocheck.report import deck_figures as DF
from eurocheck.report import render as R
from eurocheck.report import timing, write_report
from eurocheck.report import ttbi_figures as TF
from eurocheck.report.drawing import Drawing, FigureJob, draw_figures, draws, worker_count
from tests.fixtures import cli
from tests.fixtures.report_case import simple_case

ROOT = Path(__file__).resolve().parents[2]
FORK = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="forked workers: Linux")


def _jobs() -> list[FigureJob]:
    results, responses = simple_case()
    _, figs = R.planned_context(results, responses)
    return figs.jobs


@FORK
def test_figures_drawn_in_processes_are_the_same_bytes_as_drawn_here() -> None:
    jobs = _jobs()
    assert len(jobs) >= 5  # sketch, modes, acceleration, deflection, deck envelopes, ...
    here = draw_figures(jobs, processes=1)
    forked = draw_figures(jobs, processes=2)
    assert here == forked
    assert all(svg and svg.startswith("<svg ") for svg in here)


@FORK
@pytest.mark.parametrize("processes", [1, 2])
def test_an_error_in_a_figure_reaches_the_caller(processes: int) -> None:
    bad = FigureJob("mode_shapes", BF.mode_shapes, (None, None, None, None, "bad"))
    with pytest.raises(TypeError):
        draw_figures([bad, bad], processes=processes)


def sigint_handler_name(_prefix: str) -> str:
    """A stand-in figure: the name of the SIGINT handler of the process that draws it."""
    return str(signal.getsignal(signal.SIGINT))


@FORK
def test_a_drawing_worker_leaves_ctrl_c_to_the_command() -> None:
    """Ctrl-C reaches the whole process group: the workers ignore it, so the command stops
    them and says "interrupted" once, without a traceback from every worker. The command's
    own handler is Python's default one here, whatever this process inherited (a shell starts
    background jobs with Ctrl-C ignored)."""
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        jobs = [FigureJob("probe", sigint_handler_name, ("p",))] * 2
        assert draw_figures(jobs, processes=2) == [str(signal.SIG_IGN)] * 2
        # the command keeps its own handler
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, before)


def test_one_cpu_or_one_figure_draws_here(monkeypatch: pytest.MonkeyPatch) -> None:
    assert worker_count(1) == 1
    monkeypatch.setattr("os.sched_getaffinity", lambda pid: {0}, raising=False)
    assert worker_count(10) == 1
    monkeypatch.setattr("os.sched_getaffinity", lambda pid: set(range(64)), raising=False)
    assert worker_count(10) == (4 if sys.platform.startswith("linux") else 1)


def test_draws_says_which_figures_are_empty() -> None:
    one_point = {"x_m": [0.0]}
    assert not draws(DF.deck_envelopes, (one_point, [20.0], None, None, "d"))
    assert DF.deck_envelopes(one_point, [20.0], None, None, "d") is None
    env = pd.DataFrame({"train": ["A"], "speed_kmh": [100.0], "deck_acc_max_ms2": [1.0]})
    assert not draws(TF.ttbi_panels, (env, {}, "t"))
    assert TF.ttbi_panels(env, {}, "t") is None
    assert not draws(TF.irregularity, ({"x_m": [0.0]}, "i"))
    assert TF.irregularity({"x_m": [0.0]}, "i") is None
    irr = {"x_m": np.linspace(0, 10, 11), "z_m": np.zeros(11)}
    assert draws(TF.irregularity, (irr, "i"))


def test_a_figure_that_fails_while_weasyprint_fetches_it_is_raised() -> None:
    pytest.importorskip("weasyprint")

    def broken(i: int) -> bytes:
        raise ValueError(f"figure {i} failed")

    fetcher = R.figure_fetcher(broken)
    if fetcher is None:
        pytest.skip("WeasyPrint < 70: the figures go in as data URIs")
    html = f'<html><body><p>x</p><img class="fig" alt="a" src="{R.FIGURE_URL}0"></body></html>'
    with pytest.raises(ValueError, match="figure 0 failed"):
        R.layout_pdf(html, fetcher)


def test_figures_not_collected_are_dropped_when_the_drawing_closes() -> None:
    jobs = _jobs()
    with Drawing(jobs) as drawing:
        first = drawing.svg(0)
    assert first is not None and drawing.pool is None


def test_the_report_records_its_phases(tmp_path: Path) -> None:
    pytest.importorskip("weasyprint")
    results, responses = simple_case()
    clock = StepClock()
    logger = logging.getLogger("weasyprint.progress")
    before = logger.level, logger.propagate, list(logger.handlers)
    with timing.recording(clock):
        write_report(results, responses, tmp_path)
    assert (logger.level, logger.propagate, list(logger.handlers)) == before
    s = clock.seconds
    for phase in (
        "figure bridge_sketch",
        "figure deck_acceleration",
        "html",
        "pdf parse",
        "pdf styles",
        "pdf boxes",
        "pdf layout",
        "pdf draw",
        "pdf fonts + write",
        "pdf font subsetting",
    ):
        assert s.get(timing.PREFIX + phase, 0.0) > 0.0, phase
    assert s[timing.PREFIX + "pdf font subsetting"] < s[timing.PREFIX + "pdf fonts + write"]
    recorded = dict(s)
    write_report(results, responses, tmp_path / "again")  # not recording: nothing is timed
    assert clock.seconds == recorded


def test_the_command_prints_the_report_phases(tmp_path: Path) -> None:
    pytest.importorskip("weasyprint")
    case = (ROOT / "examples" / "simply-supported-20m.yaml").read_text(encoding="utf-8")
    case = case.replace("trains: [HSLM-A]", "trains: [HSLM-A1]").replace(
        "step: 5 km/h}", "step: 40 km/h, refine: false}"
    )
    path = tmp_path / "c.yaml"
    path.write_text(case, encoding="utf-8")
    proc = cli.run(str(path), "--out", str(tmp_path / "o"), "--timings", "-q")
    assert proc.returncode in (0, 1), proc.stderr
    (line,) = [x for x in proc.stderr.splitlines() if x.startswith("timings: ")]
    split = json.loads(line.removeprefix("timings: "))
    report = {k: v for k, v in split.items() if k.startswith(timing.PREFIX)}
    assert {"report: pdf layout", "report: figure deck_acceleration"} <= set(report)
    assert list(split)[-1] == "total"
    steps = [v for k, v in report.items() if k.startswith("report: pdf ") and "subsetting" not in k]
    assert 0.0 < sum(steps) <= split["outputs"]  # WeasyPrint's steps, within the outputs
