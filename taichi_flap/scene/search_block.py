"""A free-flight scene's ``search:`` block (the periodic-orbit search of section 3.1, eq. (6))
-> SearchSpec: the free joint coefficients and initial thorax states with their bounds, the
cost's weights and the search's budget; and the search's starting values read from the scene.
studies/periodic.py runs the search; this module only reads and checks what it is asked.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from ..butterfly.config import JOINTS
from ..core.errors import SceneError
from .reader import Reader

STATES = ("z", "th_t", "xd", "zd", "th_t_d")      # eq. (6)'s i; SI: m, rad, m/s, m/s, rad/s
THORAX_KEYS = {"pitch_deg": "th_t", "xd": "xd", "zd": "zd", "pitch_rate_deg": "th_t_d"}
_COEFF = re.compile(r"^(th_a|beta|eta|th)\.(mean|cos([1-9][0-9]?)|sin([1-9][0-9]?))$")


@dataclass(frozen=True)
class SearchSpec:
    """A scene's search block, checked. joints: ((coefficient, lo, hi), ...) in degrees,
    coefficient "beta.mean", "th_a.cos1", "th.sin2", ...; thorax: ((key, lo, hi), ...) in
    the thorax block's units (pitch_deg, xd, zd, pitch_rate_deg); weights: q_i by state and
    "energy" (r), dimensionless (studies/periodic.py's docstring); fd_step: a fraction of each parameter's
    range; evaluations: at most, per round; rounds: warm-up rounds at most; held_trim: round
    0, the trim of the mean forces, first (off for a start already near an orbit)."""

    joints: tuple
    thorax: tuple
    weights: dict
    fd_step: float
    evaluations: int
    rounds: int
    held_trim: bool = True

    @property
    def names(self) -> tuple:
        return tuple(k for k, _, _ in self.joints) + tuple(f"thorax.{k}" for k, _, _ in
                                                           self.thorax)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        b = list(self.joints) + list(self.thorax)
        return np.array([lo for _, lo, _ in b]), np.array([hi for _, _, hi in b])


DEFAULT_WEIGHTS = {"z": 1.0, "th_t": 1.0, "xd": 1.0, "zd": 1.0, "th_t_d": 1.0, "energy": 1e-6}


def parse_search(raw: dict, file: str) -> SearchSpec:
    """The search block of a butterfly scene mapping (SceneError naming the key)."""
    r = Reader(file)
    if raw.get("model") != "butterfly" or raw.get("mode") != "free":
        r.fail("mode", "a search needs a free-flight butterfly scene (model: butterfly, "
                       "mode: free)")
    s = r.section(raw, "search", {"joints", "thorax", "weights", "fd_step", "evaluations",
                                  "rounds", "held_trim"})
    joints, thorax = [], []
    for block, out in (("joints", joints), ("thorax", thorax)):
        d = s.get(block, {})
        if not isinstance(d, dict):
            r.fail(f"search.{block}", "expected a mapping of parameter: [low, high]")
        for k, v in d.items():
            key = f"search.{block}.{k}"
            if block == "joints" and not (isinstance(k, str) and _COEFF.match(k)):
                r.fail(key, "unknown joint coefficient (expected JOINT.mean, JOINT.cosK or "
                            f"JOINT.sinK, JOINT one of: {', '.join(JOINTS)}, K = 1, 2, ...)")
            if block == "thorax" and k not in THORAX_KEYS:
                why = (" (x and z are cyclic: shifting them shifts the whole flight, a null "
                       "direction of the cost)" if k in ("x", "z") else "")
                r.fail(key, f"unknown initial state (expected one of: "
                            f"{', '.join(THORAX_KEYS)}){why}")
            if not isinstance(v, list) or len(v) != 2:
                r.fail(key, "expected bounds [low, high]")
            lo = r.num({"low": v[0]}, f"{key}.low", lo=-1e5, hi=1e5)
            hi = r.num({"high": v[1]}, f"{key}.high", lo=-1e5, hi=1e5)
            if not lo < hi:
                r.fail(key, f"expected low < high, got [{lo:g}, {hi:g}]")
            if k == "pitch_deg" and not -180.0 <= lo < hi <= 180.0:
                r.fail(key, f"expected bounds within [-180, 180] deg, got [{lo:g}, {hi:g}]")
            out.append((k, lo, hi))
    if not joints and not thorax:
        r.fail("search", "no free parameters (expected search.joints or search.thorax)")
    w = r.section(s, "search.weights", set(DEFAULT_WEIGHTS), required=False)
    weights = {k: r.num(w, f"search.weights.{k}", default=v, lo=0.0, hi=1e12)
               for k, v in DEFAULT_WEIGHTS.items()}
    if not any(weights[k] > 0 for k in STATES):
        r.fail("search.weights", "expected a periodicity weight > 0")
    return SearchSpec(tuple(joints), tuple(thorax), weights,
                      fd_step=r.num(s, "search.fd_step", default=1e-3, lo=1e-8, hi=0.1),
                      evaluations=r.num(s, "search.evaluations", default=120, lo=2, hi=100000,
                                        integer=True),
                      rounds=r.num(s, "search.rounds", default=3, lo=1, hi=20, integer=True),
                      held_trim=r.boolean(s, "search.held_trim", True))


def start_values(raw: dict, spec: SearchSpec, file: str) -> np.ndarray:
    """The starting guess w0 from the scene (degrees, m/s), checked against the bounds."""
    joints = raw.get("kinematics", {}).get("joints", {})
    th = raw.get("thorax", {}) or {}
    w = []
    for k, lo, hi in spec.joints:
        joint, coeff = k.split(".")
        d = joints.get(joint) or {}
        if coeff == "mean":
            v = d.get("mean", 0.0)
        else:
            lst = d.get(coeff[:3]) or []
            i = int(coeff[3:]) - 1
            v = lst[i] if i < len(lst) else 0.0
        w.append((f"search.joints.{k}", float(v), lo, hi))
    for k, lo, hi in spec.thorax:
        w.append((f"search.thorax.{k}", float(th.get(k, 0.0)), lo, hi))
    for key, v, lo, hi in w:
        if not lo <= v <= hi:
            raise SceneError(file, key, f"bounds that hold the scene's starting value {v:g}, "
                                        f"got [{lo:g}, {hi:g}]")
    return np.array([v for _, v, _, _ in w])
