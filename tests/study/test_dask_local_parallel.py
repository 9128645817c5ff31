"""Dask's local ``processes`` scheduler runs a round's batches on different worker processes.

Dask sends up to ``chunksize`` (default 6) ready tasks to one worker as one chunk; with the
default, the two batches of a round of ``DaskExecutor(2)`` ran one after the other in one
process and ``--executor dask --jobs 2`` gained nothing over one worker (benchmarks/
study_overhead.py: speed-up 1.00). The check here is the worker's process id, not a timing.
"""

from __future__ import annotations

import os
import time

from eurocheck.study.executors import DaskExecutor


def slow_pid(item: int) -> int:
    """The worker's process id, after a pause long enough that one worker cannot take both."""
    time.sleep(1.0)
    return os.getpid()


def test_two_jobs_run_on_two_processes():
    ex = DaskExecutor(2, batch_seconds=0)  # one item per task
    pairs = dict(ex.map_unordered(slow_pid, [0, 1]))
    assert ex.tasks == 2
    assert len(set(pairs.values())) == 2, pairs
    assert os.getpid() not in pairs.values()
