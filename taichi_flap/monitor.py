"""Between two steps of a run: whether to stop, to stream the results, to checkpoint.

The time loops (``simulate.run_wing``, ``flight.run``) call a Monitor after every step with
what they have; it decides from the clock and the step count, and tells the loop to stop
when ``stop()`` says so (a signal, a caller's cancel). Knows nothing of the models, of files
(``run_folder.Stream`` writes them) or of Taichi.
"""
from __future__ import annotations

import time
from typing import Callable

FLUSH_SECONDS = 5.0            # the results reach the disk at least this often
CHECKPOINT_SECONDS = 60.0      # the default of --checkpoint-every


class Monitor:
    """stream: a run_folder.Stream (None: nothing written, only ``stop`` is watched);
    period_steps: recorded steps of a period (the results are flushed at least once a
    period), or None; checkpoint_every: s between checkpoints (None or 0: only at a stop);
    stop: a callable that says True when the run should stop at the end of this step;
    extra_state: a callable giving more checkpoint entries (the snapshot recorder's)."""

    def __init__(self, stream=None, period_steps: int | None = None,
                 checkpoint_every: float | None = CHECKPOINT_SECONDS,
                 stop: Callable[[], bool] | None = None,
                 extra_state: Callable[[], dict] | None = None):
        self.stream, self.period_steps = stream, period_steps
        self.checkpoint_every = checkpoint_every or None
        self.stop, self.extra_state = stop, extra_state
        now = time.perf_counter()
        self.last_flush = self.last_checkpoint = now
        self.flushed_rows = 0
        self.stopped = False

    def __call__(self, rows: int, table, summary: Callable[[], dict],
                 state: Callable[[], dict]) -> bool:
        """After a step that is not the run's last: ``rows`` rows of ``table`` are done;
        summary() is the summary so far, state() the loop's checkpoint state. True: stop."""
        self.stopped = self.stop is not None and bool(self.stop())
        if self.stream is None:
            return self.stopped
        now = time.perf_counter()
        checkpoint = self.stopped or (self.checkpoint_every is not None
                                      and now - self.last_checkpoint >= self.checkpoint_every)
        if checkpoint:
            extra = self.extra_state() if self.extra_state is not None else {}
            self.stream.checkpoint({**state(), **extra})
            self.last_checkpoint = now
        per_period = (self.period_steps is not None
                      and rows - self.flushed_rows >= self.period_steps)
        # with each checkpoint too: the files then hold at least what it holds
        if checkpoint or per_period or now - self.last_flush >= FLUSH_SECONDS:
            self.stream.flush(table, rows, summary(), interrupted=self.stopped)
            self.last_flush, self.flushed_rows = now, rows
        return self.stopped

    def stop_only(self, rows, table, summary, state) -> bool:
        """A monitor for a run inside the run (a torsion wing's rigid feedforward): it only
        watches ``stop``."""
        self.stopped = self.stop is not None and bool(self.stop())
        return self.stopped
