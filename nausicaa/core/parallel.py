"""Mapping independent jobs over a pool of forked processes, with an optional progress bar.

Results come back in job order and do not depend on the number of workers. ``inherited_map``
is for work that needs a state which cannot be pickled (a CasADi problem, a traced model): the
workers get it by fork, as a copy of the parent's memory, and only jobs and results are pickled.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Any

Mapper = Callable[[Callable[[Any], Any], Sequence[Any], str], list[Any]]
Progress = Callable[..., Iterable[Any]]  # progress(results, total=..., description=...)


def serial_map(function: Callable[[Any], Any], jobs: Sequence[Any], description: str = "") -> list[Any]:
    return [function(job) for job in jobs]


def _one_blas_thread() -> None:
    # Two workers on a 2-core machine: each keeps to one BLAS thread.
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)


def pool_map(workers: int, progress: Progress | None = None) -> Mapper:
    """A mapper over a pool of `workers` processes (serial for one), optionally wrapped in a progress bar."""

    def mapper(function, jobs, description=""):
        if workers <= 1 or len(jobs) <= 1:
            results = (function(job) for job in jobs)
            return list(progress(results, total=len(jobs), description=description) if progress else results)
        context = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(min(workers, len(jobs)), mp_context=context, initializer=_one_blas_thread) as pool:
            results = pool.map(function, jobs)
            return list(progress(results, total=len(jobs), description=description) if progress else results)

    return mapper


def labelled(progress: Callable[[Iterable[Any], int], Iterable[Any]] | None) -> Progress | None:
    """A progress(items, total) bar that already carries its label, as a mapper's progress."""
    return (lambda results, total, description="": progress(results, total)) if progress else None


_INHERITED: Any = None  # the state of the running inherited_map; forked workers see the parent's value


def _with_inherited(job: tuple[Callable[[Any, Any], Any], Any]) -> Any:
    function, argument = job
    return function(_INHERITED, argument)


def inherited_map(
    function: Callable[[Any, Any], Any],
    state: Any,
    jobs: Sequence[Any],
    workers: int,
    progress: Progress | None = None,
    description: str = "",
) -> list[Any]:
    """[function(state, job) for job in jobs] over `workers` forked processes.

    `function` must be importable by name (a module-level function); `state` is never pickled.
    """
    global _INHERITED
    if _INHERITED is not None:
        raise RuntimeError("inherited_map does not nest")
    _INHERITED = state
    try:
        return pool_map(workers, progress)(_with_inherited, [(function, job) for job in jobs], description)
    finally:
        _INHERITED = None
