"""The command line's small parts: the argument types (each a one-line error, exit 2), the
progress bar on stderr and the signals that stop a run at the end of a step.
"""
from __future__ import annotations

import argparse
import math
import sys
import time

class Progress:
    """A progress bar on stderr, shown only once a run has taken more than a few seconds.
    unit: what it counts ("steps", "frames"). The time left is estimated from the rate since
    the first call (not the start-up before it), and only once a few of them have run; the
    bar ends its line when the count is complete, so that what is printed next starts on
    its own line."""

    def __init__(self, quiet: bool, delay: float = 2.0, unit: str = "steps"):
        self.quiet, self.delay, self.unit = quiet, delay, unit
        self.t0 = time.perf_counter()
        self.last = 0.0
        self.first = None               # (time, count) of the first call
        self.total = None               # the count's total, as last reported
        self.shown = False

    def __call__(self, done: int, total: int):
        now = time.perf_counter()
        if self.first is None:
            self.first = (now, done)
        self.total = total
        if self.quiet:
            return
        if now - self.t0 < self.delay or (now - self.last < 0.25 and done < total):
            return
        self.last = now
        bar = "#" * int(30 * done / total)
        t1, n1 = self.first
        counted = done - n1
        if done >= total:
            left = "done"
        elif counted >= max(5, total // 100) and now - t1 > 0.5:
            left = f"{(now - t1) * (total - done) / counted:5.0f} s left"
        else:
            left = "estimating"
        sys.stderr.write(f"\r[{bar:<30}] {done}/{total} {self.unit}, {left:<12}")
        if done >= total:
            sys.stderr.write("\n")
        sys.stderr.flush()
        self.shown = done < total

    def close(self):
        """End the bar's line if it is still open (a run that stopped before its end)."""
        if self.shown:
            sys.stderr.write("\n")
            self.shown = False


class Stop:
    """SIGINT and SIGTERM, the first of them, as a request to stop at the end of the step (a
    second one interrupts at once)."""

    def __init__(self):
        self.signum = None

    def __enter__(self):
        import signal

        self._old = {s: signal.signal(s, self._handle) for s in (signal.SIGINT, signal.SIGTERM)}
        return self

    def _handle(self, signum, frame):
        if self.signum is not None:          # the second
            self.signum = signum
            raise KeyboardInterrupt
        self.signum = signum

    @property
    def status(self) -> int:
        """The exit status of a run stopped by the signal: 128 + its number."""
        return 128 + int(self.signum or 2)

    def __call__(self) -> bool:
        return self.signum is not None

    def __exit__(self, *exc):
        import signal

        for s, h in self._old.items():
            signal.signal(s, h)
        return False


def path_arg(text: str) -> str:
    """A path on the command line: not empty (``-o ""`` would otherwise mean the default)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a path, got an empty one")
    return text


def suffixed(*suffixes: str):
    """The type of a path argument whose file format is fixed: a path ending in one of
    ``suffixes`` (case aside); anything else is refused rather than written in another
    format under that name."""
    def check(text: str) -> str:
        path_arg(text)
        if not text.lower().endswith(suffixes):
            raise argparse.ArgumentTypeError(
                f"expected a file name ending in {' or '.join(suffixes)} (the format written), "
                f"got {text[:80]!r}")
        return text
    check.__name__ = "path"
    return check


def positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return n


def joined_ranges(argv) -> list:
    """``--y -0.12:0`` as ``--y=-0.12:0``: argparse takes a value that starts with '-' for an
    option."""
    argv, out, i = list(argv), [], 0
    while i < len(argv):
        if argv[i] in ("--x", "--y", "--z") and i + 1 < len(argv) and argv[i + 1][:1] == "-" \
                and ":" in argv[i + 1]:
            out.append(f"{argv[i]}={argv[i + 1]}")
            i += 2
            continue
        out.append(argv[i])
        i += 1
    return out


def span(text: str) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected LO:HI in m, got {text[:40]!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise argparse.ArgumentTypeError(f"expected LO:HI with LO < HI, got {text[:40]!r} (an "
                                         "empty range has no points)")
    return lo, hi


def _number(text: str, ok, what: str) -> float:
    """A finite float for which ok(v) holds; else the argument's one-line error."""
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if not (math.isfinite(v) and ok(v)):
        raise argparse.ArgumentTypeError(f"expected {what}, got {text[:40]!r}")
    return v


def finite_float(text: str) -> float:
    return _number(text, lambda v: True, "a number")


def positive_float(text: str) -> float:
    return _number(text, lambda v: v > 0, "a number > 0")


def checkpoint_seconds(text: str) -> float:
    """--checkpoint-every: core/monitor.checkpoint_interval's check, the API's too."""
    from ..core.monitor import checkpoint_interval

    try:
        return checkpoint_interval(_number(text, lambda v: True, "seconds >= 0"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds >= 0, got {text[:40]!r}") from None


def size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        w = h = 0
    if not (16 <= w <= 7680 and 16 <= h <= 7680 and w % 2 == 0 and h % 2 == 0):
        raise argparse.ArgumentTypeError(f"expected WxH in pixels, even numbers from 16 to "
                                         f"7680, got {text[:40]!r}")
    return w, h
