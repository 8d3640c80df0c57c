"""One wheel–rail pair's contact model from its data: geometry table, Hertz ellipse, law constants.

The vehicle model (:func:`sim.model.contact_setup`) and the single-wheel tool
(:mod:`sim.contact.state`) both build their contact here, so what ``crosswind contact`` evaluates
is what a simulation integrates.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from .geometry import ContactTable, tabulate, tabulate_rolled
from .hertz import HertzContact, hertz_contact, kalker_coefficients
from .law import ContactConstants
from .profiles import Profile, inclined


@dataclass(frozen=True)
class ContactModel:
    """The contact of one wheel on its rail (the other wheel is its mirror image)."""

    table: ContactTable
    hertz: HertzContact
    constants: ContactConstants


@dataclass(frozen=True)
class PairSpec:
    """What one wheel–rail pair's contact is built from (lengths [m], modulus [Pa], damping [N·s/m],
    speed [m/s], ``reference_load`` [N]: the load the Hertz ellipse is computed at; the law scales it
    with the approach, so the constants do not depend on it beyond round-off; ``shift_max`` [m]: the
    table's reach either side of centre; ``roll_table``: tabulate over the wheel's roll too;
    ``rail_rotation`` [rad]: the rail laid at an inclination this much steeper than its profile file
    draws it, :func:`sim.contact.profiles.inclined`)."""

    track_gauge: float
    flange_back_spacing: float
    taping_line_offset: float
    wheel_radius: float
    wheel_transverse_radius: float
    rail_crown_radius: float
    young_modulus: float
    poisson_ratio: float
    friction: float
    contact_damping: float
    speed: float
    reference_load: float
    gauge_depth: float = 0.014
    shift_max: float = 0.015
    roll_table: bool = False
    rail_rotation: float = 0.0


def contact_model(wheel: Profile, rail: Profile, spec: PairSpec) -> ContactModel:
    """Contact of ``wheel`` on ``rail`` as ``spec`` gives it: the geometry table, the Hertz ellipse at
    the reference load and the contact law's constants."""
    table = _table(wheel, inclined(rail, spec.rail_rotation), spec)
    hz = hertz_contact(
        wheel_radius=spec.wheel_radius,
        rail_crown_radius=spec.rail_crown_radius,
        wheel_transverse_radius=spec.wheel_transverse_radius,
        young_modulus=spec.young_modulus,
        poisson_ratio=spec.poisson_ratio,
        normal_force=spec.reference_load,
    )
    return ContactModel(table=table, hertz=hz, constants=_constants(table, hz, spec))


def _table(wheel: Profile, rail: Profile, spec: PairSpec) -> ContactTable:
    """The contact geometry table over the lateral shift (and the roll with ``spec.roll_table``)."""
    table = tabulate(
        wheel,
        rail,
        track_gauge=spec.track_gauge,
        flange_back_spacing=spec.flange_back_spacing,
        taping_line_offset=spec.taping_line_offset,
        gauge_depth=spec.gauge_depth,
        shift_max=spec.shift_max,
    )
    if not spec.roll_table:
        return table
    rolled = tabulate_rolled(
        wheel, rail, table, track_gauge=spec.track_gauge, wheel_radius=spec.wheel_radius, gauge_depth=spec.gauge_depth
    )
    return replace(table, rolled=rolled)


def _constants(table: ContactTable, hz: HertzContact, spec: PairSpec) -> ContactConstants:
    """The contact law's constants: Hertz stiffness, damping, friction and Kalker's coefficients."""
    c11, c22, c23 = kalker_coefficients(hz.a_ref, hz.b_ref)
    return ContactConstants(
        speed=spec.speed,
        wheel_radius=spec.wheel_radius,
        half_span=table.half_contact_span,
        c_hertz=hz.c_hertz,
        damping=spec.contact_damping,
        damping_depth=0.1 * hz.delta_ref,
        friction=spec.friction,
        shear_modulus=spec.young_modulus / (2 * (1 + spec.poisson_ratio)),
        ab_per_delta=hz.a_ref * hz.b_ref / hz.delta_ref,
        c11=c11,
        c22=c22,
        c23=c23,
    )
