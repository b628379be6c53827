"""Between two steps of a run: whether to stop, to stream the results, to checkpoint.

The time loops (``simulate.run_wing``, ``flight.run``) call a Monitor after every step with
what they have; it decides from the clock and the step count, and tells the loop to stop
when ``stop()`` says so (a signal, a caller's cancel). Knows nothing of the models, of files
(``run_folder.Stream`` writes them) or of Taichi.
"""
from __future__ import annotations

import contextlib
import math
import time
from typing import Callable

FLUSH_SECONDS = 5.0            # the results reach the disk at least this often
CHECKPOINT_SECONDS = 60.0      # the default of --checkpoint-every
# the first checkpoint comes early: at the end of the warm-up (the first recorded row after
# steps that recorded none), or this long after the start, whichever is first, so that a
# run killed in its first minute can still be resumed (then every checkpoint_every)
FIRST_CHECKPOINT_SECONDS = 10.0


def checkpoint_interval(value) -> float | None:
    """A caller's checkpoint_every, checked: None (the default), or a finite number of
    seconds >= 0 (0: only at a stop); ValueError for anything else (a bool, text, a
    negative or non-finite number). The one check of both the API and --checkpoint-every."""
    if value is None:
        return None
    if hasattr(value, "item"):
        value = value.item()            # a NumPy scalar (an array of one too)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"checkpoint_every: expected seconds >= 0, got {value!r:.40}")
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"checkpoint_every: expected seconds >= 0, got {value!r}")
    return float(value)


class Monitor:
    """stream: a run_folder.Stream (None: nothing written, only ``stop`` is watched);
    period_steps: recorded steps of a period (the results are flushed at least once a
    period), or None; checkpoint_every: s between checkpoints (None or 0: only at a stop),
    the first one earlier (FIRST_CHECKPOINT_SECONDS);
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
        self.checkpoints = 0           # written so far
        self.warming = False           # a step so far recorded no row: a warm-up

    def __call__(self, rows: int, table, summary: Callable[[], dict],
                 state: Callable[[], dict]) -> bool:
        """After a step that is not the run's last: ``rows`` rows of ``table`` are done;
        summary() is the summary so far, state() the loop's checkpoint state. True: stop."""
        stopped = self.stop is not None and bool(self.stop())
        if self.stream is None:
            return stopped
        now = time.perf_counter()
        checkpoint = stopped or self._due(rows, now)
        if checkpoint:
            extra = self.extra_state() if self.extra_state is not None else {}
            self.stream.checkpoint({**state(), **extra})
            self.last_checkpoint = now
            self.checkpoints += 1
        per_period = (self.period_steps is not None
                      and rows - self.flushed_rows >= self.period_steps)
        # with each checkpoint too: the files then hold at least what it holds
        if checkpoint or per_period or now - self.last_flush >= FLUSH_SECONDS:
            self.stream.flush(table, rows, summary(), interrupted=stopped)
            self.last_flush, self.flushed_rows = now, rows
        return stopped


    def _due(self, rows: int, now: float) -> bool:
        """Whether a checkpoint is due after this step (FIRST_CHECKPOINT_SECONDS)."""
        if self.checkpoint_every is None:
            return False
        if self.checkpoints == 0:
            end_of_warmup = self.warming and rows > 0
            self.warming = self.warming or rows == 0
            return end_of_warmup or now - self.last_checkpoint >= min(
                FIRST_CHECKPOINT_SECONDS, self.checkpoint_every)
        return now - self.last_checkpoint >= self.checkpoint_every


class CheckpointMismatch(ValueError):
    """A checkpoint whose entries do not fit the run that reads them (another scene's)."""


@contextlib.contextmanager
def checkpoint_entries():
    """Around a loop's reading of its checkpoint: a missing entry or an array of another
    shape there is a CheckpointMismatch (and not mistaken for the loop's own errors)."""
    try:
        yield
    except (KeyError, ValueError) as exc:
        raise CheckpointMismatch(str(exc)[:120]) from None


def loop_state(table, rows: int, wall_s: float, vl, **more) -> dict:
    """The checkpoint entries of a time loop: its first ``rows`` rows of ``table``, the wall
    time so far (s), the lattice's state (``vl.state()``, none without a lattice) and the
    loop's own entries ``more`` (as loop.<name>)."""
    out = {"loop.table": table[:rows].copy(), "loop.wall_s": wall_s,
           **{f"loop.{k}": v for k, v in more.items()}}
    if vl is not None:
        out.update({"vl." + k: v for k, v in vl.state().items()})
    return out


def restore_loop(resume: dict, table, vl) -> tuple[int, float]:
    """Take back loop_state's rows into ``table`` and the lattice's state into ``vl``;
    returns (rows, wall time so far in s). Inside checkpoint_entries."""
    with checkpoint_entries():
        rows = len(resume["loop.table"])
        table[:rows] = resume["loop.table"]
        if vl is not None:
            vl.restore({k[len("vl."):]: v for k, v in resume.items() if k.startswith("vl.")})
        return rows, float(resume["loop.wall_s"])
