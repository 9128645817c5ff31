"""How a TTBI sweep's passages are batched and spread over worker processes: passages of one
train (its speeds and rail profiles) are marched together by
:func:`~eurocheck.solvers.ttbi.solve_ttbi_batch`, in batches as large as the lanes' shared work
and their histories' memory allow, dealt so that every worker is busy
(:mod:`eurocheck.solvers.ttbi_sweep` builds the tasks and reads the results)."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor

__all__ = ["MAX_BATCH", "MAX_BATCH_SAMPLES", "batch_size_limit", "batched", "batches"]

#: Most passages marched together (``solve_ttbi_batch``): the lanes share the substitutions'
#: index work, so the time per passage falls with the batch up to about this size (measured:
#: benchmarks/ttbi.py, the batch table).
MAX_BATCH = 16
#: Most history values the passages of one batch record together (one passage's limit is
#: ``ttbi_sweep.MAX_HISTORY_SAMPLES``): 0.8 GB of float64 per worker; batches of long passages
#: are smaller.
MAX_BATCH_SAMPLES = 1e8


def batches(n_lanes: int, n_groups: int, jobs: int, max_size: int = MAX_BATCH) -> list[range]:
    """How the ``n_lanes`` passages of each group (a train's speeds and rail profiles) are
    split into batches marched together: as large as possible (at most ``max_size``), yet
    with at least ``jobs`` batches in all when there are enough passages, so that every worker
    is busy. The lanes are dealt to the batches in turn (lanes are ordered by speed, so every
    batch gets slow and fast passages alike and the batches cost about the same)."""
    per_group = max(1, math.ceil(jobs / max(n_groups, 1))) if jobs > 1 else 1
    size = max(1, min(max_size, math.ceil(n_lanes / per_group)))
    n_batches = math.ceil(n_lanes / size)
    return [range(i, n_lanes, n_batches) for i in range(n_batches)]


def batch_size_limit(samples_per_passage: float) -> int:
    """Most passages of ``samples_per_passage`` recorded values in one batch:
    :data:`MAX_BATCH`, fewer where their histories would pass :data:`MAX_BATCH_SAMPLES`."""
    return int(max(1, min(MAX_BATCH, MAX_BATCH_SAMPLES // max(samples_per_passage, 1.0))))


def batched(fn: Callable, tasks: list, per_train: int, jobs: int, args_of: Callable,
            max_size: int) -> Iterator:  # fmt: skip
    """``fn`` over the batches of ``tasks`` (``(train, vehicles, speed, realisation,
    profile)``, ordered by train, speed, profile, ``per_train`` of each train; a batch is
    (speed, profile) lanes of one train, at most ``max_size``, :func:`batches`),
    ``args_of(vehicles, speeds, profiles)`` giving ``fn``'s argument for the batch's passages;
    results yielded in the order of ``tasks``."""
    n_trains = len(tasks) // per_train
    batch_args, batch_tasks = [], []
    for first in range(0, len(tasks), per_train):
        for chunk in batches(per_train, n_trains, jobs, max_size):
            lanes = [tasks[first + i] for i in chunk]
            batch_args.append(args_of(lanes[0][1], [t[2] for t in lanes], [t[4] for t in lanes]))
            batch_tasks.append([first + i for i in chunk])
    done: dict[int, object] = {}
    upto = 0  # results are yielded in the order of tasks as soon as they are complete
    for ix, results in zip(batch_tasks, passages(fn, batch_args, jobs), strict=True):
        done.update(zip(ix, results, strict=True))
        while upto in done:
            yield done.pop(upto)
            upto += 1


def passages(fn: Callable, args: list, jobs: int):
    """``map(fn, args)``, over ``jobs`` worker processes when there is more than one passage;
    results in the order of ``args``."""
    if jobs > 1 and len(args) > 1:
        with ProcessPoolExecutor(max_workers=min(jobs, len(args))) as pool:
            yield from pool.map(fn, args)
    else:
        yield from map(fn, args)
