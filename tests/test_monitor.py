"""Between two steps (taichi_flap/core/monitor.Monitor): when a run checkpoints. The first
checkpoint comes early, at the end of the warm-up or FIRST_CHECKPOINT_SECONDS after the
start, whichever is first, so that a run killed in its first minute can be resumed; then
one every checkpoint_every seconds."""
import pytest

from taichi_flap.core import monitor


class Clock:
    def __init__(self):
        self.t = 1000.0

    def __call__(self):
        return self.t


class Stream:
    """Counts what the monitor asks to be written."""

    def __init__(self):
        self.checkpoints, self.flushes = [], 0

    def checkpoint(self, state):
        self.checkpoints.append(state["rows"])

    def flush(self, *a, **k):
        self.flushes += 1


@pytest.fixture
def clock(monkeypatch):
    c = Clock()
    monkeypatch.setattr(monitor.time, "perf_counter", c)
    return c


def steps(m, clock, rows_per_step, dt):
    """Call the monitor once a step; rows_per_step: the rows done after each step."""
    for rows in rows_per_step:
        clock.t += dt
        m(rows, None, dict, lambda rows=rows: {"rows": rows})


def test_the_first_checkpoint_is_at_the_end_of_the_warm_up(clock):
    """Eight warm-up steps (no rows) of 0.5 s, then recorded ones: the first checkpoint is
    after the first recorded step, 4.5 s in, long before 60 s; the next 60 s after it."""
    s = Stream()
    m = monitor.Monitor(s, period_steps=None, checkpoint_every=60.0)
    steps(m, clock, [0] * 8 + list(range(1, 200)), 0.5)
    assert s.checkpoints[0] == 1
    assert s.checkpoints[1] == 1 + 120          # 60 s of 0.5 s steps later


def test_without_a_warm_up_the_first_checkpoint_is_after_ten_seconds(clock):
    s = Stream()
    m = monitor.Monitor(s, period_steps=None, checkpoint_every=60.0)
    steps(m, clock, range(1, 100), 1.0)
    assert monitor.FIRST_CHECKPOINT_SECONDS == 10.0
    assert s.checkpoints == [10, 70]


def test_a_shorter_interval_and_zero_are_respected(clock):
    """checkpoint_every below ten seconds: the first is at the interval; 0: only at a stop."""
    s = Stream()
    steps(monitor.Monitor(s, checkpoint_every=3.0), clock, range(1, 10), 1.0)
    assert s.checkpoints == [3, 6, 9]
    s = Stream()
    steps(monitor.Monitor(s, checkpoint_every=0), clock, [0] * 5 + list(range(1, 50)), 1.0)
    assert s.checkpoints == []
