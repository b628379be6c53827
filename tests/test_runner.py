"""The study runner's meter (taichi_flap/studies/runner.Metered): how busy a study kept its
workers, from the jobs' own run times."""
import concurrent.futures as cf
import time

import pytest

from taichi_flap.studies import runner


class Threads:
    """An executor of this module's shape on threads, so that sleeping jobs overlap."""

    def __init__(self, workers):
        self.workers = workers
        self._pool = cf.ThreadPoolExecutor(max_workers=workers)

    def submit(self, fn, *args):
        return self._pool.submit(fn, *args)

    as_completed = staticmethod(cf.as_completed)

    def close(self, cancel=False):
        self._pool.shutdown(wait=not cancel)


def nap(seconds, value):
    time.sleep(seconds)
    return value


@pytest.mark.parametrize("jobs, expected", [(2, 1.0), (3, 0.75), (1, 0.5)])
def test_busy_is_the_jobs_time_over_workers_times_the_wall(jobs, expected):
    """Equal jobs of 0.3 s on two workers: two fill both (busy 1), three leave one worker
    idle for the last job (3 x 0.3 / (2 x 0.6) = 0.75), one leaves it idle throughout."""
    meter = runner.Metered(Threads(2))
    futures = [meter.submit(nap, 0.3, i) for i in range(jobs)]
    got = sorted(f.result() for f in meter.as_completed(futures))
    rep = meter.report()
    meter.close()
    assert got == list(range(jobs))          # the values come through, each once
    assert rep["workers"] == 2 and rep["jobs"] == jobs
    assert rep["busy"] == pytest.approx(expected, abs=0.08)


def test_a_result_asked_for_twice_counts_once_and_in_process_is_one_worker():
    meter = runner.Metered(runner.InProcess())
    fut = meter.submit(nap, 0.2, "x")
    assert [f.result() for f in meter.as_completed([fut])] == ["x"]
    assert fut.result() == "x"
    rep = meter.report()
    assert rep["workers"] == 1 and 0.2 <= meter.busy_s < 0.3
    assert rep["busy"] == pytest.approx(1.0, abs=0.1)
    assert runner.busy_line(rep).startswith("workers busy ")
    assert runner.busy_line({"workers": None, "busy": None, "wall_s": 1.0}) is None
