"""Track irregularity: published spectra, their seeded realisation, measured CSV, sine.

Four channels along the route distance X [m]: vertical profile v, alignment a, cross level
c (height difference left minus right rail) and gauge deviation g. Rails:
left lateral = a + g/2, right lateral = a - g/2; left vertical = v + c/2, right = v - c/2
(lateral positive to the left, vertical positive up).

Spectra (TB/T 3352-2014; the German high-speed spectra as used in vehicle-dynamics studies):
* TB/T 3352-2014 ballastless track: S(f) = A/f^n piecewise, f [1/m], S [mm²/(1/m)];
* German high-speed low/high disturbance (one-sided PSD in Ω [rad/m]); the cross-level
  formula (A_v/b²) gives the roll *angle*, converted to a height difference over 2b.
Realisation: random phases on a uniform wavenumber grid Δf = 1/L (one inverse FFT), kept
between the configured wavelengths, amplitude sqrt(2 S Δf) per component.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
from numba import njit

from .params import CsvIrregularity, CurveLayout, NoIrregularity, SineIrregularity, SpectrumIrregularity, Track
from .units import kmh

CHANNELS = ("vertical", "alignment", "cross_level", "gauge")

_TBT3352 = {  # breaks [1/m], A [mm²·m], n [-]
    "vertical": (
        [0.0187, 0.0474, 0.1533],
        [1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4],
        [3.3891, 1.9271, 1.3643, 3.4516],
    ),
    "alignment": ([0.045, 0.1234], [3.9513e-3, 1.1047e-2, 7.5633e-4], [1.8670, 1.5354, 2.8171]),
    "cross_level": ([0.0258, 0.1163], [3.6148e-3, 4.3685e-2, 4.5867e-3], [1.7278, 1.0461, 2.0939]),
    "gauge": ([0.1090, 0.2938], [5.4978e-2, 5.0701e-3, 1.8778e-4], [0.8282, 1.9037, 4.5948]),
}

_GERMAN = {  # Aa, Av, Ag [m·rad]
    "german_low": (2.119e-7, 4.032e-7, 5.32e-8),
    "german_high": (6.125e-7, 1.080e-6, 1.032e-7),
}
_OMEGA_C, _OMEGA_R, _OMEGA_S, _B_HALF = 0.8246, 0.0206, 0.438, 0.75


def tbt3352_psd(channel: str, f: np.ndarray) -> np.ndarray:
    """TB/T 3352 one-sided PSD [m²/(1/m)] at spatial frequency ``f`` [1/m]."""
    breaks, a, n = _TBT3352[channel]
    seg = np.searchsorted(np.asarray(breaks), f)
    return np.asarray(a)[seg] / f ** np.asarray(n)[seg] * 1e-6


def german_psd(level: str, channel: str, f: np.ndarray) -> np.ndarray:
    """German high-speed PSD converted to [m²/(1/m)] at ``f`` [1/m] (Ω = 2πf)."""
    aa, av, ag = _GERMAN[level]
    om = 2 * np.pi * f
    base = _OMEGA_C**2 / ((om**2 + _OMEGA_R**2) * (om**2 + _OMEGA_C**2))
    if channel == "vertical":
        s = av * base
    elif channel == "alignment":
        s = aa * base
    else:
        shaped = base * om**2 / (om**2 + _OMEGA_S**2)
        s = (av / _B_HALF**2) * shaped * (2 * _B_HALF) ** 2 if channel == "cross_level" else ag * shaped
    return s * 2 * np.pi  # S(Ω)dΩ = S(f)df


@dataclass(frozen=True)
class Irregularity:
    """Channels sampled on a uniform grid ``x`` [m]; ``rails`` is (4, n): left lateral,
    right lateral, left vertical, right vertical [m]; ``slopes`` their d/dX [-]."""

    x: np.ndarray
    channels: dict[str, np.ndarray]
    rails: np.ndarray
    slopes: np.ndarray

    @property
    def dx(self) -> float:
        return float(self.x[1] - self.x[0])

    def at(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rail values and slopes at route positions ``X`` (k,): two (4, k) arrays (linear
        interpolation, clamped at the ends)."""
        X = np.asarray(X, dtype=float)
        if X.ndim == 1 and X.size <= 64:  # a few positions: compiled, no temporaries
            vals, slopes = np.empty((4, X.size)), np.empty((4, X.size))
            _interp_rails_into(self.rails, self.slopes, self.x, X, 0.0, 1.0, vals, slopes)
            return vals, slopes
        u = np.clip((X - self.x[0]) / self.dx, 0.0, len(self.x) - 1.000001)
        i = u.astype(int)
        w = u - i
        vals = self.rails[:, i] * (1 - w) + self.rails[:, i + 1] * w
        slopes = self.slopes[:, i] * (1 - w) + self.slopes[:, i + 1] * w
        return vals, slopes

    def into(self, X0: np.ndarray, d: float, speed: float, now: np.ndarray, rate: np.ndarray) -> None:
        """The rails at route positions ``X0`` + ``d`` [m] into ``now`` (4, k) and their time rates at
        ``speed`` [m/s] (slope × speed) into ``rate``: :meth:`at` for the per-step call, in place."""
        _interp_rails_into(self.rails, self.slopes, self.x, X0, d, speed, now, rate)


@njit(cache=True)
def _interp_rails_into(rails, slopes, x, X0, d, speed, now, rate):
    """:meth:`Irregularity.at` at X0 + d element by element, into ``now`` and (the slopes times
    ``speed``) into ``rate``: the same arithmetic as the array path."""
    x0 = x[0]
    dx = x[1] - x[0]
    top = rails.shape[1] - 1.000001
    for j in range(X0.shape[0]):
        u = (X0[j] + d - x0) / dx
        if u < 0.0:
            u = 0.0
        elif u > top:
            u = top
        i = int(u)
        w = u - i
        for c in range(4):
            now[c, j] = rails[c, i] * (1 - w) + rails[c, i + 1] * w
            rate[c, j] = (slopes[c, i] * (1 - w) + slopes[c, i + 1] * w) * speed


def kick_pulse(x: np.ndarray, start: float, length: float, amplitude: float) -> np.ndarray:
    """The 1 − cos pulse a/2·(1 − cos(2π(x − start)/length)) on [start, start + length], zero elsewhere [m]."""
    u = (x - start) / length
    return np.where((u >= 0.0) & (u <= 1.0), 0.5 * amplitude * (1.0 - np.cos(2.0 * np.pi * u)), 0.0)


def _rails(x: np.ndarray, ch: dict[str, np.ndarray], fade: np.ndarray, kick=None, start: float = 0.0) -> Irregularity:
    ch = {k: v * fade for k, v in ch.items()}
    if kick is not None:  # on top of the faded irregularity, at its own place
        ch["alignment"] = ch["alignment"] + kick_pulse(x, start + kick.position, kick.length, kick.amplitude)
    rails = np.vstack(
        [
            ch["alignment"] + 0.5 * ch["gauge"],
            ch["alignment"] - 0.5 * ch["gauge"],
            ch["vertical"] + 0.5 * ch["cross_level"],
            ch["vertical"] - 0.5 * ch["cross_level"],
        ]
    )
    slopes = np.gradient(rails, x, axis=1)
    return Irregularity(x=x, channels=ch, rails=rails, slopes=slopes)


def realise(
    spec,
    length: float,
    *,
    fade_start: float,
    fade_length: float,
    base_dir: Path = Path("."),
    dx: float = 0.05,
    kick=None,
) -> Irregularity:
    """Irregularity along route X in [0, length] m with a linear fade-in from ``fade_start``
    over ``fade_length`` [m] (the vehicle never starts on a step); ``kick`` (params.LateralKick) adds
    its alignment pulse ``kick.position`` after ``fade_start`` (where the leading wheelset starts)."""
    n = int(2 ** np.ceil(np.log2(length / dx + 1)))
    x = np.arange(n) * dx
    if fade_length > 0:
        fade = np.clip((x - fade_start) / fade_length, 0.0, 1.0)
    else:
        fade = (x >= fade_start).astype(float)
    zero = np.zeros_like(x)
    ch = {c: zero.copy() for c in CHANNELS}
    if isinstance(spec, NoIrregularity):
        pass
    elif isinstance(spec, SineIrregularity):
        ch[spec.channel] = spec.amplitude * np.sin(2 * np.pi * x / spec.wavelength)
    elif isinstance(spec, SpectrumIrregularity):
        L = n * dx
        f = np.fft.rfftfreq(n, dx)
        band = (f >= 1 / spec.wavelength_max) & (f <= 1 / spec.wavelength_min)
        rng = np.random.default_rng(spec.seed)
        for c in CHANNELS:
            psd = np.zeros_like(f)
            fb = f[band]
            psd[band] = tbt3352_psd(c, fb) if spec.spectrum == "tbt3352" else german_psd(spec.spectrum, c, fb)
            amp = np.sqrt(2 * psd / L)
            phase = rng.uniform(0, 2 * np.pi, f.size)
            spectrum = amp * np.exp(1j * phase) * n / 2
            ch[c] = spec.amplitude_scale * np.fft.irfft(spectrum, n)
    elif isinstance(spec, CsvIrregularity):
        import pandas as pd

        path = Path(spec.path)
        path = path if path.is_absolute() else base_dir / path
        df = pd.read_csv(path)
        need = ["distance_m"] + [f"{c}_mm" for c in CHANNELS]
        missing = [c for c in need if c not in df.columns]
        if missing:
            raise ValueError(f"{path}: missing columns {missing}; need {need}")
        for c in CHANNELS:
            ch[c] = np.interp(x, df["distance_m"].to_numpy(), df[f"{c}_mm"].to_numpy() * 1e-3)
    else:  # pragma: no cover - guarded by the schema
        raise TypeError(f"unknown irregularity {spec!r}")
    return _rails(x, ch, fade, kick, fade_start)


SEGMENTS = ("approach", "transition in", "circle", "transition out", "exit")


@dataclass(frozen=True)
class Layout:
    """Design geometry of the track centre line on a uniform grid ``x`` [m] of route position.

    ``curvature`` κ [1/m] (positive: curving left), ``roll`` of the track plane [rad]
    (positive: left rail up; the outer rail is raised, so a left curve rolls negative),
    ``heading`` ψ = ∫κ dX [rad] and ``lateral`` Y = ∫ψ dX [m] (small angles, in the frame of
    the straight approach), ``curvature_rate`` dκ/dX [1/m²].
    """

    x: np.ndarray
    curvature: np.ndarray
    roll: np.ndarray
    heading: np.ndarray
    lateral: np.ndarray
    curvature_rate: np.ndarray
    ends: tuple[float, ...]  # route positions where the approach, transition, circle, transition end [m]
    straight: bool

    def at(self, X: np.ndarray) -> dict[str, np.ndarray]:
        """κ, roll, heading, lateral and dκ/dX at route positions ``X`` (linear interpolation)."""
        return {name: np.interp(X, self.x, getattr(self, name)) for name in LAYOUT_CHANNELS}

    @cached_property
    def _channels(self) -> np.ndarray:
        """The channels of :data:`LAYOUT_CHANNELS` stacked (5, n)."""
        return np.ascontiguousarray(np.stack([getattr(self, n) for n in LAYOUT_CHANNELS]))

    def at_few(self, X: np.ndarray) -> np.ndarray:
        """:meth:`at` for the per-step call, compiled: (5, k) κ, roll, heading, lateral, dκ/dX."""
        return _interp_layout(self.x, self._channels, X)

    def segment(self, X: float) -> str:
        """Name of the segment at route position ``X`` [m]."""
        if self.straight:
            return "straight"
        return SEGMENTS[int(np.searchsorted(np.asarray(self.ends), X, side="right"))] if X >= 0 else "approach"


LAYOUT_CHANNELS = ("curvature", "roll", "heading", "lateral", "curvature_rate")


@njit(cache=True)
def _interp_layout(x, channels, X):
    """np.interp of every channel (c, n) at ``X`` (k,): (c, k), as :meth:`Layout.at` (numba's np.interp)."""
    out = np.empty((channels.shape[0], X.shape[0]))
    for c in range(channels.shape[0]):
        out[c] = np.interp(X, x, channels[c])
    return out


def layout_geometry(layout: CurveLayout | None, length: float, *, start: float = 0.0, dx: float = 0.05) -> Layout:
    """Centre-line geometry over route X in [0, length] m (straight when ``layout`` is None);
    the layout's positions count from route position ``start`` [m] (the leading wheelset's
    start, so ``approach`` is the straight the vehicle runs before the first transition)."""
    x = np.arange(int(np.ceil(length / dx)) + 2) * dx
    zero = np.zeros_like(x)
    if layout is None:
        return Layout(x, zero, zero, zero, zero, zero, (), True)
    sign = 1.0 if layout.direction == "left" else -1.0
    e0 = start + layout.approach
    e1 = e0 + layout.transition_in
    e2 = e1 + layout.circle
    e3 = e2 + layout.transition_out
    # fraction of full curvature and cant along the route: 0, linear up, 1, linear down, 0
    frac = np.interp(x, [e0, e1, e2, e3], [0.0, 1.0, 1.0, 0.0], left=0.0, right=0.0)
    kappa = sign * frac / layout.radius
    roll = -sign * np.arcsin(frac * layout.cant_height / layout.cant_base)
    heading = np.concatenate([[0.0], np.cumsum(0.5 * (kappa[1:] + kappa[:-1]) * dx)])
    lateral = np.concatenate([[0.0], np.cumsum(0.5 * (heading[1:] + heading[:-1]) * dx)])
    return Layout(x, kappa, roll, heading, lateral, np.gradient(kappa, x), (e0, e1, e2, e3), False)


def describe(track: Track, speed: float | None = None) -> str:
    """One line for reports: the track's name and its curve, if any (m, mm), as a train at
    ``speed`` [m/s] runs it (a curve with speed groups needs the speed)."""
    k = track.lateral_kick
    kick = "" if k is None else (
        f"; a {k.amplitude * 1e3:g} mm lateral kick over {k.length:g} m, {k.position:g} m after the start"
    )  # fmt: skip
    if track.irregularity.kind == "none" and "without irregularity" not in track.name:
        kick = "; its irregularity removed" + kick
    if abs(track.track_gauge - 1.435) > 1e-6:
        kick = f"; gauge {track.track_gauge * 1e3:g} mm" + kick
    if track.rail_inclination is not None:
        kick = f"; rails at 1:{1 / math.tan(track.rail_inclination):.0f}" + kick
    lay = track.layout
    if lay is None:
        return f"{track.name} (straight){kick}"
    if lay.speed_groups is not None:
        if speed is None:
            groups = ", ".join(f"≤ {kmh(g.up_to):.0f} km/h: {g.cant * 1e3:.0f} mm" for g in lay.speed_groups)
            return f"{track.name}; {lay.direction} curve R {lay.radius:g} m, cant by speed group ({groups}){kick}"
        lay = lay.for_speed(speed)
    return (
        f"{track.name}; {lay.direction} curve R {lay.radius:g} m, cant {lay.cant_height * 1e3:.0f} mm, "
        f"transitions {lay.transition_in:g} m / {lay.transition_out:g} m, circle {lay.circle:g} m, "
        f"after {lay.approach:g} m of straight{kick}"
    )
