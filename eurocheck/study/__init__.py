"""Parametric and code-comparison studies: the case pipeline mapped over a grid of cases.

``eurocheck study STUDY.yaml`` (or :func:`run_study`) expands the study file into cells
(:mod:`~eurocheck.study.spec`, :mod:`~eurocheck.study.grid`), runs the unfinished ones on an
executor (:mod:`~eurocheck.study.executors`: serial, local process pool or Dask) and keeps one row
per cell and model in a resumable Parquet store (:mod:`~eurocheck.study.store`).
"""

from typing import Any

__all__ = ["StudySummary", "compare_models", "run_study"]


def __getattr__(name: str) -> Any:
    """Import :mod:`eurocheck.study.run` (pandas, the pipeline) only when it is used, so that
    registering the ``study`` command costs the ``eurocheck`` command nothing."""
    if name in __all__:
        from eurocheck.study import run

        return getattr(run, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
