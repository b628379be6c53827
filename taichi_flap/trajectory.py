"""Prescribed joint trajectories: Fourier series in the flapping frequency (NumPy).

theta(t) = a0 + sum_k (a_k cos(k w t) + b_k sin(k w t)), w = 2 pi / T, with analytic first
and second derivatives. Angles in rad here; the scene gives them in degrees.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Fourier:
    """mean rad; cos, sin: (K,) rad, harmonics 1..K; period s."""

    mean: float
    cos: tuple[float, ...]
    sin: tuple[float, ...]
    period: float

    def __call__(self, t: float) -> tuple[float, float, float]:
        """(angle rad, rate rad/s, acceleration rad/s^2) at t."""
        w = 2.0 * np.pi / self.period
        k = np.arange(1, max(len(self.cos), len(self.sin)) + 1)
        a = np.zeros(k.size)
        b = np.zeros(k.size)
        a[:len(self.cos)] = self.cos
        b[:len(self.sin)] = self.sin
        c, s = np.cos(k * w * t), np.sin(k * w * t)
        kw = k * w
        return (float(self.mean + a @ c + b @ s), float(kw @ (b * c - a * s)),
                float(-(kw * kw) @ (a * c + b * s)))

    def extremes(self, n: int = 2000) -> tuple[float, float]:
        """(min, max) over a period, rad."""
        v = [self(t)[0] for t in np.linspace(0.0, self.period, n, endpoint=False)]
        return min(v), max(v)


class Stacked:
    """Several Fourier series of one period evaluated together: one cos/sin of the harmonics
    per call instead of one per joint (a butterfly step evaluates four joints twice)."""

    def __init__(self, series):
        series = list(series)
        self.period = series[0].period
        if any(f.period != self.period for f in series):
            raise ValueError("stacked series need one period")
        K = max(max(len(f.cos), len(f.sin)) for f in series)
        self.mean = np.array([f.mean for f in series])
        self.a = np.zeros((len(series), K))
        self.b = np.zeros((len(series), K))
        for n, f in enumerate(series):
            self.a[n, :len(f.cos)] = f.cos
            self.b[n, :len(f.sin)] = f.sin
        self.kw = np.arange(1, K + 1) * (2.0 * np.pi / self.period)

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(angles rad, rates rad/s, accelerations rad/s^2), each (n,), at t."""
        ph = self.kw * t
        c, s = np.cos(ph), np.sin(ph)
        ac, bs = self.a * c, self.b * s
        return (self.mean + (ac + bs).sum(axis=1), (self.b * c - self.a * s) @ self.kw,
                -((ac + bs) @ (self.kw * self.kw)))


def fit(fn, period: float, harmonics: int, n: int = 4096) -> Fourier:
    """Least-squares Fourier series of a periodic function fn(t) (rad) over one period."""
    t = np.linspace(0.0, period, n, endpoint=False)
    y = np.array([fn(x) for x in t])
    F = np.fft.rfft(y) / n
    return Fourier(float(F[0].real), tuple(2.0 * F[1:harmonics + 1].real),
                   tuple(-2.0 * F[1:harmonics + 1].imag), period)
