"""Start-up: seconds from ``ti.init`` to a run's first step in a fresh process whose Taichi
offline cache is warm, with the lighter frontend (core/runtime._lighter_frontend) against
Taichi's own ($TAICHI_FLAP_FULL_DEBUG_INFO=1), alternated in one run (issue 29, item 2).

    python tools/bench_startup.py [--repeat 3]

For each scene (the wing model's steady AR 4, the tethered and the free-flight butterfly,
shortened: the first step is what is timed) it runs --repeat pairs of fresh processes, the
two frontends alternating, after one unmeasured run of each that fills the cache, and
prints the minimum and median of each and the ratio of the medians. The target of issue 29
is 0.5 s; nothing here passes or fails.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FULL_DEBUG_ENV = "TAICHI_FLAP_FULL_DEBUG_INFO"     # core/runtime.FULL_DEBUG_ENV (this parent
                                                   # process does not import Taichi)
SCENES = ("scenes/validation/steady_ar4.yaml", "scenes/tethered.yaml", "scenes/free_flight.yaml")
CHILD = """
import json, sys, time
sys.path.insert(0, {root!r})
from taichi_flap.core import runtime
runtime.ensure("cpu", quiet=True)
t_init = time.perf_counter()
from taichi_flap import api, scene
path = {path!r}
over = ({{"time": {{"duration": 1.0}}}} if "validation" in path else
        {{"time": {{"steps_per_period": 100, "periods": 1, "warmup_periods": 1}}}})
sc = scene.load(path, over)
first = []

class Stop(Exception):
    pass

def progress(done, total):
    first.append(time.perf_counter())
    raise Stop

try:
    api.run(sc, progress=progress)
except Stop:
    pass
print(json.dumps({{"first_step_s": first[0] - t_init}}))
"""


def once(path: str, full: bool) -> float:
    env = dict(os.environ)
    env.pop(FULL_DEBUG_ENV, None)
    if full:
        env[FULL_DEBUG_ENV] = "1"
    out = subprocess.run([sys.executable, "-c", CHILD.format(root=str(ROOT), path=path)],
                         cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])["first_step_s"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    print(f"{'scene':<36} {'lighter min / median s':>24} {'Taichi own min / median s':>27}"
          f" {'ratio':>6}")
    for path in SCENES:
        once(path, False), once(path, True)                       # fill the cache
        light, full = [], []
        for _ in range(args.repeat):
            light.append(once(path, False))
            full.append(once(path, True))
        ratio = statistics.median(light) / statistics.median(full)
        print(f"{path:<36} {min(light):>11.2f} / {statistics.median(light):<10.2f}"
              f" {min(full):>13.2f} / {statistics.median(full):<11.2f} {ratio:>6.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
