"""Forked process pools: results in job order, whatever the number of workers; unpicklable state by fork."""

from __future__ import annotations

import os
import pickle
import threading

import pytest

from nausicaa.core import parallel
from nausicaa.core.parallel import inherited_map, pool_map


class Unpicklable:
    def __init__(self, offset: int):
        self.offset = offset
        self.lock = threading.Lock()  # what a CasADi problem is to pickle: refused


def shifted(state: Unpicklable, job: int) -> tuple[int, int]:
    return job + state.offset, os.getpid()


def square(job: int) -> int:
    return job * job


def test_the_state_could_not_travel_by_pickle():
    with pytest.raises(TypeError):
        pickle.dumps(Unpicklable(1))


def test_inherited_map_gives_the_serial_results_in_job_order_from_forked_workers():
    state = Unpicklable(100)
    serial = inherited_map(shifted, state, list(range(12)), workers=1)
    forked = inherited_map(shifted, state, list(range(12)), workers=2)
    assert [value for value, _ in forked] == [value for value, _ in serial] == list(range(100, 112))
    assert {pid for _, pid in serial} == {os.getpid()}
    assert os.getpid() not in {pid for _, pid in forked}


def test_inherited_map_does_not_nest_and_leaves_no_state_behind():
    def nested(state, job):
        return inherited_map(shifted, state, [job], workers=1)

    with pytest.raises(RuntimeError, match="does not nest"):
        inherited_map(nested, Unpicklable(0), [1], workers=1)
    assert parallel._INHERITED is None


def test_pool_map_reports_every_result_to_the_progress_bar_with_its_description():
    seen = []

    def progress(results, total, description):
        seen.append((total, description))
        return results

    assert pool_map(2, progress)(square, [1, 2, 3], "squares") == [1, 4, 9]
    assert seen == [(3, "squares")]
