"""What streaming and checkpointing cost a run: the tethered butterfly with no output folder,
with one (the time series streamed, summary.json rewritten, a checkpoint every 60 s: the
command's default) and with a checkpoint after every step (the worst case), alternated in
one process after a first run that compiles the kernels, the ratios to the bare run printed
(the machine is noisy: compare ratios of one run, not seconds across runs). The time is the
time loop's (summary.json's wall_time_s, every flush and checkpoint inside it), not the
figure a run with a folder draws after it.

    python tools/bench_stream.py [--spp 200] [--repeat 3]
"""
from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from taichi_flap import api
from taichi_flap.core import monitor
from taichi_flap.files import run_folder  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spp", type=int, default=200, help="steps a period (default 200)")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    over = {"time": {"steps_per_period": args.spp, "warmup_periods": 1, "periods": 2}}
    scene = ROOT / "scenes" / "tethered.yaml"
    scratch = Path(tempfile.mkdtemp(prefix="bench_stream_"))
    api.run(scene, over)                                    # compiles the kernels
    # the time inside the monitor (its flushes and checkpoints), measured directly: the
    # loops' difference alone is within the machine's noise
    inside = [0.0]
    call = monitor.Monitor.__call__

    def timed(self, *a):
        t0 = time.perf_counter()
        try:
            return call(self, *a)
        finally:
            inside[0] += time.perf_counter() - t0
    monitor.Monitor.__call__ = timed
    cases = {"no folder": None, "folder, checkpoint every 60 s": 60.0,
             "folder, checkpoint every step": 1e-9}
    loop = {k: [] for k in cases}
    share = {k: [] for k in cases}
    for r in range(args.repeat):
        for name, every in cases.items():
            out = None if every is None else scratch / f"{r}_{every}"
            inside[0] = 0.0
            res = api.run(scene, over, outdir=out, checkpoint_every=every)
            loop[name].append(res.summary["wall_time_s"])
            share[name].append(inside[0] / res.summary["wall_time_s"])
    ckpt = scratch / "ckpt"
    api.run(scene, over, outdir=ckpt, stop=lambda: True)
    size = (ckpt / run_folder.CHECKPOINT).stat().st_size
    shutil.rmtree(scratch, ignore_errors=True)
    base = min(loop["no folder"])
    print(f"tethered butterfly, {args.spp} steps a period, 1 warm-up + 2 recorded periods, "
          f"{args.repeat} runs of each, alternated: the time loop's min / median (s), its "
          "min over the bare run's, and the share of the loop spent in the monitor (its "
          "flushes and checkpoints; median)")
    for name in cases:
        print(f"  {name:32s} {min(loop[name]):7.2f} / {statistics.median(loop[name]):7.2f}"
              f"   x {min(loop[name]) / base:.3f}   monitor {statistics.median(share[name]):.2%}")
    print(f"  one checkpoint: {size / 1024:.0f} KiB")


if __name__ == "__main__":
    main()
