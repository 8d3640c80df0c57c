"""One wheel on its rail in a prescribed state: the model's contact law outside the vehicle.

The state follows the input of CONTACT's wheel–rail module (E.A.H. Vollebregt, repository
eve70a/CONTACT): the wheelset's lateral shift, yaw and roll, its pitch rate, the rolling speed
and the prescribed vertical force FZ on this wheel; the normal force then follows from the
contact angle and the tangential forces, as in CONTACT. The model's own pieces answer: the
rigid contact table of :mod:`sim.contact.geometry` (roll neglected, as in a simulation), the
creepages and the Hertz + Kalker/Shen–Hedrick–Elkins kernel of :mod:`sim.contact.law`. Only the
wheelset height is solved here, so that the kernel's vertical force equals FZ.

Conventions of the results (CONTACT's): track axes x forward, y to the RIGHT, z DOWN; forces are
those of the wheel ON THE RAIL [N]; FN along the contact normal, FX longitudinal and FS lateral in
the contact plane; the contact angle is the rotation from the track's z axis to the normal
(positive for the left wheel's tread, negative for the right's). Inputs use the same axes: a
positive lateral shift moves the wheelset to the right, towards the right wheel's flange; yaw is
positive about z down, roll about x; the pitch rate of forward rolling is negative (−V/r0).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field
from scipy.optimize import brentq

from ..errors import InputError
from ..params import Inclination, Length, Pressure, Strict
from .law import creep_forces, creepages, wheel_geometry, wheel_kernel
from .profiles import ProfileError, load_profile
from .setup import ContactModel, PairSpec, contact_model

MAX_YAW = 0.050  # rad: beyond it a wheelset is derailing, not running (and the linear creepages fail)


class ContactStateError(InputError):
    """A contact state or setting outside what the contact model can answer: names the option,
    the value and the allowed range."""


class ContactSetting(Strict):
    """A wheel–rail pair and its materials, as CONTACT's input gives them (``configs/contact/``)."""

    name: str
    source: str
    wheel_profile: str
    rail_profile: str
    track_gauge: Length = Field(gt=0)
    gauge_depth: Length = Field(default="14 mm", gt=0, description="gauge measured this far below the rail top")
    flange_back_spacing: Length = Field(gt=0)
    taping_line_offset: Length = Field(default="70 mm", gt=0, description="flange back to taping line")
    wheel_radius: Length = Field(gt=0, description="nominal rolling radius at the taping line")
    wheel_transverse_radius: Length | Literal["inf"] = "inf"
    rail_crown_radius: Length = Field(gt=0)
    shear_modulus: Pressure = Field(gt=0)
    poisson_ratio: float = Field(gt=0, lt=0.5)
    friction: float = Field(gt=0, le=1.0)
    rail_inclination: Inclination | None = Field(
        None, description="the rails' inclination as laid ('1:40', '1:20'); None: as the profile file draws it"
    )
    rail_profile_inclination: Inclination | None = Field(
        None, description="the inclination the rail profile file is drawn at; required with rail_inclination"
    )
    base_dir: Path = Field(default=Path("."), exclude=True)

    def model(self, speed: float = 2.0, reference_load: float = 1e4) -> ContactModel:
        """The model's contact of this pair at rolling ``speed`` [m/s] (no normal damping: CONTACT's
        cases are steady)."""
        paths = {k: (self.base_dir / getattr(self, k)).resolve() for k in ("wheel_profile", "rail_profile")}
        for key, path in paths.items():
            if not path.is_file():
                raise ProfileError(f"{key}: profile file {path} not found")
        rt = self.wheel_transverse_radius
        spec = PairSpec(
            track_gauge=self.track_gauge,
            gauge_depth=self.gauge_depth,
            flange_back_spacing=self.flange_back_spacing,
            taping_line_offset=self.taping_line_offset,
            wheel_radius=self.wheel_radius,
            wheel_transverse_radius=float("inf") if rt == "inf" else rt,
            rail_crown_radius=self.rail_crown_radius,
            young_modulus=2.0 * self.shear_modulus * (1.0 + self.poisson_ratio),
            poisson_ratio=self.poisson_ratio,
            friction=self.friction,
            contact_damping=0.0,
            speed=speed,
            reference_load=reference_load,
            shift_max=0.020,  # a wheel beyond 15 mm is a state of its own here, not a derailed run
            roll_table=True,
            rail_rotation=self.rail_rotation,
        )
        return contact_model(
            load_profile(paths["wheel_profile"], "wheel"), load_profile(paths["rail_profile"], "rail"), spec
        )

    @property
    def rail_rotation(self) -> float:
        """How much steeper [rad] the rails are laid than their profile file draws them."""
        if self.rail_inclination is None:
            return 0.0
        if self.rail_profile_inclination is None:
            raise ContactStateError(
                f"rail_inclination: give rail_profile_inclination too, the inclination {self.rail_profile!r} is "
                "drawn at (e.g. '1:40')"
            )
        return self.rail_inclination - self.rail_profile_inclination


def load_setting(path: str | Path) -> ContactSetting:
    """Read a contact setting YAML file (units as strings, unknown keys refused)."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise ContactStateError(f"contact setting file {path} not found")
    data = yaml.safe_load(path.read_text()) or {}
    try:
        return ContactSetting(**data, base_dir=path.parent)
    except ValueError as exc:
        raise ContactStateError(f"{path}: {exc}") from exc


def _check(name: str, value: float, lo: float, hi: float, unit: str, *, open_low: bool = False) -> None:
    bad = not (lo < value <= hi) if open_low else not (lo <= value <= hi)
    if not math.isfinite(value) or bad:
        low = "(" if open_low else "["
        raise ContactStateError(f"{name} = {value:g} {unit} is outside the allowed range {low}{lo:g}, {hi:g}] {unit}")


def _check_state(cm: ContactModel, side: str, lateral_shift: float, yaw: float, roll: float, vertical_force: float,
                 speed: float, roll_geometry: str) -> None:  # fmt: skip
    """A CONTACT state inside the model's range, or :class:`ContactStateError` naming the option,
    its value and the range allowed."""
    if side not in ("left", "right"):
        raise ContactStateError(f"wheel = {side!r}: allowed 'left' or 'right'")
    if roll_geometry not in ("neglected", "tabulated"):
        raise ContactStateError(f"--roll-geometry = {roll_geometry!r}: allowed 'neglected' or 'tabulated'")
    sigma = 1.0 if side == "left" else -1.0
    reach = -sigma * np.array([float(cm.table.shift[0]), float(cm.table.shift[-1])]) * 1e3
    _check("--lateral-shift", lateral_shift * 1e3, float(reach.min()), float(reach.max()), "mm")
    _check("--yaw", abs(yaw) * 1e3, 0.0, MAX_YAW * 1e3, "mrad (absolute value)")
    _check("--roll", abs(roll) * 1e3, 0.0, 50.0, "mrad (absolute value)")
    _check("--vertical-force", vertical_force, 0.0, 1e6, "N", open_low=True)
    _check("--speed", speed, 0.0, 150.0, "m/s", open_low=True)
    if cm.table.contact_lost(-sigma * lateral_shift):
        raise ContactStateError(
            f"no contact: at lateral shift {lateral_shift * 1e3:g} mm the {side} wheel's profile does not reach its "
            "rail (the table's contact point lies on the end of the wheel profile)"
        )


def evaluate_wheel(
    cm: ContactModel,
    *,
    side: Literal["left", "right"],
    lateral_shift: float,
    yaw: float = 0.0,
    roll: float = 0.0,
    vertical_force: float,
    speed: float = 2.0,
    pitch_rate: float | None = None,
    roll_geometry: Literal["neglected", "tabulated"] = "tabulated",
) -> dict:
    """The contact of one wheel in a CONTACT state (SI inputs: m, rad, N, m/s, rad/s; the module
    docstring gives the axes). Returns ``{"patches": [patch]}`` with the patch in mm, N, N·mm, rad:
    y_rail_mm (position on the rail profile, CONTACT's rail coordinates), contact_angle_rad,
    rolling_radius_mm, approach_mm, normal_force_N, longitudinal_force_N, lateral_force_N,
    spin_moment_Nmm (None: the law has no spin moment), creepages {longitudinal, lateral, spin_per_mm}.
    ``roll_geometry`` (``solver.contact_roll``): "tabulated" (default) reads the table over the wheel's
    roll and shift, "neglected" at the shift alone. A state outside the model's range: ContactStateError."""
    _check_state(cm, side, lateral_shift, yaw, roll, vertical_force, speed, roll_geometry)
    t, k = cm.table, cm.constants
    sigma = 1.0 if side == "left" else -1.0
    # this model's axes: y to the left, z up; the shift towards this wheel's own flange
    s = -sigma * lateral_shift
    # the law's r0 is the centred rolling radius (the spin V/r0 rolls a centred wheelset freely)
    r0 = k.wheel_radius + t.centred_radius_offset
    spind = 0.0 if pitch_rate is None else -pitch_rate - speed / r0
    c = k.vector()
    c[0], c[1] = speed, r0
    grid = t.grid2() if roll_geometry == "tabulated" else replace(t, rolled=None).grid2()
    rise, sin_d, cos_d, dr, e = wheel_geometry(sigma, sigma * s, roll, *grid)
    # the wheelset in this model's axes: yaw and pitch flip with y and z, roll does not
    yaw_m, half = -yaw, t.half_contact_span

    def kernel(dn: float):
        z = rise - dn / cos_d - sigma * half * roll
        args = (z, roll, yaw_m, 0.0, 0.0, 0.0, 0.0, 0.0, spind, rise, sin_d, cos_d, dr, e, 0.0, 0.0, 0.0, 0.0)
        return wheel_kernel(sigma, c, *args)

    dn_top = 10.0 * (vertical_force / (k.c_hertz * cos_d * max(cos_d - k.friction * sin_d, 0.05))) ** (2.0 / 3.0)
    dn = brentq(lambda d: kernel(d)[2] - vertical_force, 0.0, dn_top, xtol=1e-13, rtol=1e-12)
    fx, fy, fz, _, _, _, n, f_eta, _, _ = kernel(dn)  # f_eta: the lateral creep force in the contact plane
    b = half + e
    xi_x, xi_y, spin = creepages(
        sigma, speed, r0, b, r0 + dr, yaw_m, 0.0, 0.0, 0.0, 0.0, spind, sin_d, cos_d, dr, 0.0, 0.0
    )
    y_rail = -sigma * (half + s + e - t.rail_offset)  # contact on the rail profile, CONTACT's rail coordinates
    patch = {
        "y_rail_mm": y_rail * 1e3,
        "contact_angle_rad": sigma * math.atan2(sin_d, cos_d),
        "rolling_radius_mm": (r0 + dr) * 1e3,
        "approach_mm": dn * 1e3,
        "normal_force_N": n,
        "longitudinal_force_N": -fx,
        "lateral_force_N": f_eta,
        "spin_moment_Nmm": None,
        # CONTACT's creepages are the rail's slip on the wheel, this law's the wheel's on the rail
        "creepages": {"longitudinal": -xi_x, "lateral": xi_y, "spin_per_mm": spin * 1e-3},
    }
    return {"patches": [patch]}


def law_at_creepages(cm: ContactModel, *, normal_force: float, longitudinal: float, lateral: float, spin_per_mm: float):
    """The law's creep forces on the rail (FX, FS) [N] at a normal force [N] and creepages given in
    CONTACT's convention (spin in rad/mm): the creep law alone, without this model's geometry."""
    k = cm.constants
    ab = k.ab_per_delta * (normal_force / k.c_hertz) ** (2.0 / 3.0)
    f_lon, f_lat = creep_forces(
        k.shear_modulus, ab, k.c11, k.c22, k.c23, k.friction * normal_force, -longitudinal, lateral, spin_per_mm * 1e3
    )
    return -f_lon, f_lat
