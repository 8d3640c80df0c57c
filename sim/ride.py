"""Ride comfort: Sperling's ride index W (GB/T 5599, Sperling's Wertungsziffer).

For an acceleration of amplitude A [g] at frequency f [Hz] the index is
W = 7.08 · (A³ · F(f) / f)^(1/10), with the frequency correction F(f) of GB/T 5599:

* vertical: F = 0.325 f² (0.5–5.9 Hz), 400 / f² (5.9–20 Hz), 1 (above 20 Hz);
* lateral: F = 0.8 f² (0.5–5.4 Hz), 650 / f² (5.4–26 Hz), 1 (above 26 Hz).

(7.08 = 0.896 · 981^0.3, Sperling's constant for A in cm/s².) A measured signal is split into
its spectral lines (one-sided amplitude spectrum of each window, 0.5–40 Hz) and the lines combine
as W = (Σ W_i¹⁰)^(1/10). ASSUMPTION (the window handling is this module's, not the standard's
text): 5 s windows, untapered (a harmonic with whole periods in the window is one line, its
amplitude exact), the largest window's index reported.
"""

from __future__ import annotations

import numpy as np

from .resample import uniform

G = 9.81  # m/s² per g (the module's unit of A)


def sperling_weighting(f: np.ndarray, direction: str) -> np.ndarray:
    """GB/T 5599 frequency correction F(f) [-] at frequencies ``f`` [Hz]; direction vertical | lateral."""
    f = np.asarray(f, dtype=float)
    if direction == "vertical":
        knee, low, high, top = 5.9, 0.325, 400.0, 20.0
    elif direction == "lateral":
        knee, low, high, top = 5.4, 0.8, 650.0, 26.0
    else:
        raise ValueError(f"direction = {direction!r}: allowed 'vertical' or 'lateral'")
    return np.where(f < knee, low * f**2, np.where(f <= top, high / np.maximum(f, 1e-12) ** 2, 1.0))


def sperling_index(a: np.ndarray, rate: float, direction: str, *, window_s: float = 5.0) -> float:
    """W of an acceleration history ``a`` [m/s²] (n,) sampled at ``rate`` [Hz]: the largest over
    ``window_s`` windows (a shorter record is one window) of the combined spectral lines' index."""
    a = np.asarray(a, dtype=float)
    n = int(round(window_s * rate))
    if a.size < 16:
        return float("nan")
    n = min(n, a.size)
    best = 0.0
    f = np.fft.rfftfreq(n, 1.0 / rate)
    band = (f >= 0.5) & (f <= 40.0)
    weight = sperling_weighting(f[band], direction) / f[band]
    for start in range(0, a.size - n + 1, n):
        seg = a[start : start + n] - a[start : start + n].mean()
        amp = 2.0 * np.abs(np.fft.rfft(seg))[band] / n  # one-sided amplitude of each line [m/s²]
        best = max(best, float(7.08 * np.sum((amp / G) ** 3 * weight) ** 0.1))
    return best


def floor_accelerations(cb_a: np.ndarray, x: float, dz: float) -> tuple[np.ndarray, np.ndarray]:
    """Lateral and vertical acceleration [m/s²] of the car-body floor point ``x`` [m] ahead of and
    ``dz`` [m] above the car body's centre of gravity, from its coordinates' second derivatives
    ``cb_a`` (nt, 6: x, y, z, roll, pitch, yaw; small angles): a_y = ÿ + x·ψ̈ − dz·φ̈, a_z = z̈ − x·θ̈."""
    return cb_a[:, 1] + x * cb_a[:, 5] - dz * cb_a[:, 3], cb_a[:, 2] - x * cb_a[:, 4]


def ride_indices(t: np.ndarray, cb_a: np.ndarray, *, points_x, dz: float, rate: float, skip_s: float) -> dict:
    """Sperling's lateral and vertical index, each the largest over the floor points ``points_x``
    [m] (e.g. above each bogie centre and mid-car) of a car body's accelerations ``cb_a`` (nt, 6) at
    solver times ``t`` [s] (resampled to ``rate`` [Hz] from ``skip_s`` on)."""
    if t.size < 2 or t[-1] - skip_s < 1.0:
        return {}
    acc = uniform(t, cb_a.T, rate, skip_s).T
    lat, vert = [], []
    for x in points_x:
        ay, az = floor_accelerations(acc, x, dz)
        lat.append(sperling_index(ay, rate, "lateral"))
        vert.append(sperling_index(az, rate, "vertical"))
    return {"sperling_lateral": float(max(lat)), "sperling_vertical": float(max(vert))}
