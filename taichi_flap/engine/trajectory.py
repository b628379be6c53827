"""Prescribed joint trajectories: Fourier series in the flapping frequency (NumPy).

theta(t) = a0 + sum_k (a_k cos(k w t) + b_k sin(k w t)), w = 2 pi / T, with analytic first
and second derivatives. Angles in rad here; the scene gives them in degrees.
"""
from __future__ import annotations

import math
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
        """(min, max) over a period, rad, from n samples (all at once: one call a sample
        cost a summary a tenth of a second)."""
        t = np.linspace(0.0, self.period, n, endpoint=False)
        v = Stacked([self]).angles(t)[0]
        return float(v.min()), float(v.max())


class Stacked:
    """Several Fourier series of one period evaluated together (a butterfly step evaluates
    four joints twice): the angles, rates and accelerations are one product of a constant
    matrix H (3n, 2K) with the harmonics' [cos(k w t), sin(k w t)] (2K,)."""

    def __init__(self, series):
        series = list(series)
        self.period = series[0].period
        if any(f.period != self.period for f in series):
            raise ValueError("stacked series need one period")
        n = len(series)
        K = max(max(len(f.cos), len(f.sin)) for f in series)
        self.mean = np.array([f.mean for f in series])
        self.a = np.zeros((n, K))
        self.b = np.zeros((n, K))
        for i, f in enumerate(series):
            self.a[i, :len(f.cos)] = f.cos
            self.b[i, :len(f.sin)] = f.sin
        self.kw = np.arange(1, K + 1) * (2.0 * np.pi / self.period)
        self._kw = self.kw.tolist()
        a, b, kw = self.a, self.b, self.kw
        # d/dt (a cos + b sin) = kw (b cos - a sin); d2/dt2 = -kw^2 (a cos + b sin)
        self.H = np.block([[a, b], [b * kw, -a * kw], [-a * kw * kw, -b * kw * kw]])
        self._n = n

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(angles rad, rates rad/s, accelerations rad/s^2), each (n,), at t."""
        t = float(t)
        ph = [w * t for w in self._kw]          # math on a few scalars: no NumPy call
        v = self.H.dot(np.array([math.cos(p) for p in ph] + [math.sin(p) for p in ph]))
        n = self._n
        return self.mean + v[:n], v[n:2 * n], v[2 * n:]

    def angles(self, t: np.ndarray) -> np.ndarray:
        """The angles (n, len(t)) at the times t (m,), rad."""
        ph = np.multiply.outer(self.kw, np.asarray(t, dtype=float))
        return self.mean[:, None] + self.a @ np.cos(ph) + self.b @ np.sin(ph)


def fit(fn, period: float, harmonics: int, n: int = 4096) -> Fourier:
    """Least-squares Fourier series of a periodic function fn(t) (rad) over one period."""
    t = np.linspace(0.0, period, n, endpoint=False)
    y = np.array([fn(x) for x in t])
    F = np.fft.rfft(y) / n
    return Fourier(float(F[0].real), tuple(2.0 * F[1:harmonics + 1].real),
                   tuple(-2.0 * F[1:harmonics + 1].imag), period)


@dataclass(frozen=True)
class ThoraxPath:
    """A prescribed thorax path in I over the warm-up periods (t <= 0, the release at t = 0):
    for each of (x m, z m, th_t rad), q(t) = start + rate t + F(t) - F(0), with F a
    zero-mean Fourier series of the motion's period. The path passes through ``start`` at
    the release and moves on by rate T each period, so a path fitted to one period of a
    flight (``fit_path``) repeats that period with its drift: a warm-up on it sheds the wake
    that the flight itself would have left behind it.

    start: (3,) (x, z, th_t) at t = 0; rate: (3,) m/s, m/s, rad/s; series: three Fourier
    (their means unused)."""

    start: tuple[float, float, float]
    rate: tuple[float, float, float]
    series: tuple[Fourier, Fourier, Fourier]

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(q (3,), qd (3,)) of (x, z, th_t) at t: m, rad and m/s, rad/s."""
        q, qd = np.array(self.start, float), np.array(self.rate, float)
        q += qd * t
        for i, f in enumerate(self.series):
            v, vd, _ = f(t)
            q[i] += v - f(0.0)[0]
            qd[i] += vd
        return q, qd


def fit_path(t: np.ndarray, q: np.ndarray, period: float, harmonics: int) -> ThoraxPath:
    """The ThoraxPath through one flown period: t (m+1,) from 0 to the period in equal steps,
    q (3, m+1) the thorax's (x, z, th_t) at those times. The rate is the period's mean
    (q(T) - q(0)) / T; the drift-free remainder, zero at both ends, is fitted by its first
    ``harmonics`` Fourier terms (the discrete transform of its m samples: a least-squares
    fit)."""
    t = np.asarray(t, float)
    q = np.asarray(q, float)
    m = t.size - 1
    start = q[:, 0]
    rate = (q[:, -1] - q[:, 0]) / period
    rest = q[:, :m] - start[:, None] - np.multiply.outer(rate, t[:m])
    series = []
    for row in rest:
        F = np.fft.rfft(row) / m
        k = min(harmonics, (m - 1) // 2)      # below the Nyquist frequency
        series.append(Fourier(0.0, tuple((2.0 * F[1:k + 1].real).tolist()),
                              tuple((-2.0 * F[1:k + 1].imag).tolist()), period))
    return ThoraxPath(tuple(start.tolist()), tuple(rate.tolist()), tuple(series))
