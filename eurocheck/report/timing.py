"""Where the report's time goes: named phases, recorded into the caller's clock (``--timings``).

The command wraps the writing of the outputs in :func:`recording` with its step clock (the
pipeline's ``StepClock``: ``clock(name)`` times a block, ``clock.seconds`` holds the sums);
the report then records each phase under ``report: <phase>``: every figure, the figures as a
whole, the HTML templates, WeasyPrint's own steps (parsing, styles, boxes, layout, drawing,
fonts and writing, from its documented ``weasyprint.progress`` logger) and the font
subsetting. Without :func:`recording` nothing is timed and nothing is changed.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Iterator, Mapping
from contextlib import AbstractContextManager, contextmanager, nullcontext
from contextvars import ContextVar
from typing import Protocol

__all__ = [
    "PREFIX",
    "WEASYPRINT_STEPS",
    "Clock",
    "add",
    "phase",
    "recording",
    "weasyprint_steps",
]

#: Prefix of the report's phases among the command's timings.
PREFIX = "report: "

#: WeasyPrint's progress steps (``Step N - ...``, the first word after "Step") → phase.
WEASYPRINT_STEPS = {
    1: "pdf parse",
    2: "pdf parse",
    3: "pdf styles",
    4: "pdf boxes",
    5: "pdf layout",
    6: "pdf draw",
    7: "pdf fonts + write",
}


class Clock(Protocol):
    """What :func:`recording` needs of a clock: ``clock(name)`` times a block into
    ``clock.seconds[name]`` (summed over calls)."""

    seconds: dict[str, float]

    def __call__(self, step: str) -> AbstractContextManager[None]: ...


_CLOCK: ContextVar[Clock | None] = ContextVar("eurocheck_report_clock", default=None)


@contextmanager
def recording(clock: Clock | None) -> Iterator[None]:
    """Record the report's phases into ``clock`` while the block runs (``None``: nothing)."""
    token = _CLOCK.set(clock)
    try:
        yield
    finally:
        _CLOCK.reset(token)


def phase(name: str) -> AbstractContextManager[None]:
    """Time the block as the report phase ``name`` (a no-op unless :func:`recording`)."""
    clock = _CLOCK.get()
    return nullcontext() if clock is None else clock(PREFIX + name)


def add(name: str, seconds: float) -> None:
    """Add ``seconds`` measured elsewhere (e.g. in a worker process) to the phase ``name``."""
    clock = _CLOCK.get()
    if clock is not None:
        key = PREFIX + name
        clock.seconds[key] = clock.seconds.get(key, 0.0) + seconds


class _StepHandler(logging.Handler):
    """Charges the time between WeasyPrint's progress messages to the step that was running."""

    def __init__(self, steps: Mapping[int, str]) -> None:
        super().__init__(logging.INFO)
        self.steps = steps
        self.current: str | None = None
        self.since = time.perf_counter()

    def switch(self, name: str | None) -> None:
        now = time.perf_counter()
        if self.current is not None:
            add(self.current, now - self.since)
        self.current, self.since = name, now

    def emit(self, record: logging.LogRecord) -> None:
        words = str(record.msg).split()
        if len(words) > 1 and words[0] == "Step" and words[1].isdigit():
            name = self.steps.get(int(words[1]))
            if name is not None and name != self.current:
                self.switch(name)


@contextmanager
def weasyprint_steps(steps: Mapping[int, str] = WEASYPRINT_STEPS) -> Iterator[None]:
    """Time WeasyPrint's steps inside the block, from its ``weasyprint.progress`` logger.

    Only while :func:`recording`; the logger's level, handlers and propagation are put back
    afterwards (meanwhile its messages do not propagate to the root logger).
    """
    if _CLOCK.get() is None:
        yield
        return
    logger = logging.getLogger("weasyprint.progress")
    handler = _StepHandler(steps)
    saved = logger.level, logger.propagate
    logger.setLevel(logging.INFO)
    logger.propagate = False
    logger.addHandler(handler)
    try:
        yield
    finally:
        handler.switch(None)
        logger.removeHandler(handler)
        logger.setLevel(saved[0])
        logger.propagate = saved[1]
