"""The rules that end a run early, checked before every step on the last converged state.

* ``diverged``: a wheelset coordinate is not finite;
* ``flange_climb``: a wheelset shifted beyond ``max_lateral_shift`` towards a flange;
* ``wheel_lift``: a wheel more than ``max_wheel_lift`` (default the flange height) above its rail;
* ``unloaded`` (only with ``stop_at_full_unloading``): both wheels on one side of a bogie off
  their rails for as long as the metrics' post-processing window (``hold``, which the model reads
  from :func:`sim.metrics.full_unloading_window`), so the post-processed unloading reads complete.

The state is compared with the rails at the state's own time (the start of the step), not the
time the step ends at.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..contact.geometry import ContactTable
from ..contact.law import wheel_geometry


class StopRules:
    def __init__(self, sc, table: ContactTable, drop: float, n_wheelsets: int, *, hold: float, car_names=None):
        """``hold`` [s]: how long both wheels of a bogie side must be off their rails to stop (the
        metrics' post-processing window at the run's slowest speed)."""
        s = sc.solver
        self.s_lim = s.max_lateral_shift
        self.lift_lim = s.max_wheel_lift or table.flange_height
        self.stop_unloaded = s.stop_at_full_unloading
        self.hold = hold
        self.skip = sc.postprocess.skip_time_s  # the metrics ignore what happens before
        self.table, self.drop = table, drop
        self.grid = table.grid2()  # the contact law's own geometry (over the roll when it is tabulated)
        self.half = table.half_contact_span
        self.n_bogies = n_wheelsets // 2
        self.unloaded_since = np.full((2, self.n_bogies), np.nan)  # (side L/R, bogie): start [s]
        self.car_names = list(car_names or [])

    def bogie_name(self, j: int) -> str:
        if self.n_bogies == 2:
            return ("front", "rear")[j]
        if len(self.car_names) * 2 == self.n_bogies:
            return f"{self.car_names[j // 2]} car's {('front', 'rear')[j % 2]}"
        return f"{j + 1}."

    def wheelset_name(self, i: int) -> str:
        """Wheelset i (from 0 over the whole train) as the metrics name it."""
        if len(self.car_names) > 1:
            return f"{self.car_names[i // 4]} car's wheelset {i % 4 + 1}"
        return f"wheelset {i + 1}"

    def check(self, t_state: float, qs: np.ndarray, rails: np.ndarray) -> tuple[str, str] | None:
        """(status, reason) to stop with, or None; ``qs`` (n, 6) wheelset coordinates at
        ``t_state`` [s], ``rails`` (4, n) the rails' left y, right y, left z, right z there [m]."""
        finite, s_max, iw_s, g_max, iw_g, gaps = _screen(
            np.ascontiguousarray(qs, dtype=float), np.ascontiguousarray(rails, dtype=float), self.drop, self.half,
            *self.grid,
        )  # fmt: skip
        if not finite:
            return "diverged", f"non-finite wheelset state at t = {t_state:.3f} s"
        if s_max > self.s_lim:
            return (
                "flange_climb",
                f"{self.wheelset_name(iw_s)} shifted {s_max * 1e3:.1f} mm "
                f"towards its flange at t = {t_state:.3f} s (limit {self.s_lim * 1e3:.1f} mm)",
            )
        # vertical gap of every wheel above its rail (rigid-contact height at the current shift);
        # gap > 0 is exactly the contact law's zero normal force
        for si in range(2):
            if self.stop_unloaded and t_state >= self.skip:
                stop = self._unloading(si, gaps[si], t_state)
                if stop:
                    return stop
            if g_max[si] > self.lift_lim:
                iw = int(iw_g[si])
                return (
                    "wheel_lift",
                    f"{self.wheelset_name(iw)} {'left' if si == 0 else 'right'} wheel "
                    f"{g_max[si] * 1e3:.1f} mm off its rail "
                    f"at t = {t_state:.3f} s (limit {self.lift_lim * 1e3:.1f} mm, the flange height)",
                )
        return None

    def _unloading(self, si: int, gap: np.ndarray, t_state: float) -> tuple[str, str] | None:
        for j in range(self.n_bogies):
            if not (gap[2 * j] > 0.0 and gap[2 * j + 1] > 0.0):
                self.unloaded_since[si, j] = np.nan
                continue
            if np.isnan(self.unloaded_since[si, j]):
                self.unloaded_since[si, j] = t_state
            if t_state - self.unloaded_since[si, j] >= self.hold:
                return (
                    "unloaded",
                    f"both {'left' if si == 0 else 'right'} wheels of the {self.bogie_name(j)} bogie off their rails "
                    f"from t = {self.unloaded_since[si, j]:.3f} s to {t_state:.3f} s (unloading complete for "
                    f"{self.hold * 1e3:.0f} ms, the metrics' post-processing window)",
                )
        return None


@njit(cache=True)
def _nan_max(a):
    """(largest element, its first index) of ``a`` (n,); NaN (and its index) if any is NaN, as np.max."""
    m, k = a[0], 0
    for i in range(a.shape[0]):
        if np.isnan(a[i]):
            return a[i], i
        if a[i] > m:
            m, k = a[i], i
    return m, k


@njit(cache=True)
def _screen(qs, rails, drop, half, roll0, inv_dr, shift0, inv_ds, cols):
    """What :meth:`StopRules.check` tests, compiled: (all of ``qs`` finite, the largest shift towards
    a flange [m], its wheelset, each side's largest gap (2,) [m], its wheelset (2,), the gaps (2, n))
    (:func:`_shifts_and_gaps`; the shifts and gaps are not computed for a non-finite state)."""
    n = qs.shape[0]
    g_max = np.zeros(2)
    iw_g = np.zeros(2, dtype=np.int64)
    for i in range(n):
        for k in range(qs.shape[1]):
            if not np.isfinite(qs[i, k]):
                return False, 0.0, 0, g_max, iw_g, np.zeros((2, n))
    s, gaps = _shifts_and_gaps(qs, rails, drop, half, roll0, inv_dr, shift0, inv_ds, cols)
    per_ws = np.empty(n)  # each wheelset's larger shift of its two wheels
    for i in range(n):
        per_ws[i] = max(s[0, i], s[1, i]) if not (np.isnan(s[0, i]) or np.isnan(s[1, i])) else np.nan
    s_max, iw_s = _nan_max(per_ws)
    for si in range(2):
        g_max[si], iw_g[si] = _nan_max(gaps[si])
    return True, s_max, iw_s, g_max, iw_g, gaps


@njit(cache=True)
def _shifts_and_gaps(qs, rails, drop, half, roll0, inv_dr, shift0, inv_ds, cols):
    """Each wheel's shift towards its own flange [m] and its height above its rail [m], (2, n) each
    (left, right), for wheelset coordinates ``qs`` (n, 6) and ``rails`` (4, n); the rigid-contact
    height is the contact law's own (:func:`sim.contact.law.wheel_geometry`)."""
    n = qs.shape[0]
    s = np.empty((2, n))
    gap = np.empty((2, n))
    for i in range(n):
        y = qs[i, 1]
        s[0, i] = y - rails[0, i]
        s[1, i] = -(y - rails[1, i])
    for si in range(2):
        sigma = 1.0 - 2.0 * si
        for i in range(n):
            z_w = qs[i, 2] - drop + sigma * half * qs[i, 3]
            rise = wheel_geometry(sigma, qs[i, 1] - rails[si, i], qs[i, 3], roll0, inv_dr, shift0, inv_ds, cols)[0]
            gap[si, i] = z_w - rails[2 + si, i] - rise
    return s, gap
