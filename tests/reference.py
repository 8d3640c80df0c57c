"""Reference values the tests check the model against: published closed forms (GB/T 5599's
Sperling index of one harmonic, Jia et al.'s acceleration of a driven train), the contact kernel on
named values, one gust realisation, and every default of the scenario schema."""

from __future__ import annotations

import json
import typing

from pydantic import BaseModel

from sim.contact.law import ContactConstants, wheel_kernel
from sim.motion import car_mass, tread_forces
from sim.params import Scenario
from sim.ride import G, sperling_weighting
from sim.turbulence import GustSeries, realise_gusts


def sperling_sine(amplitude: float, frequency: float, direction: str) -> float:
    """GB/T 5599's W of one harmonic acceleration of ``amplitude`` [m/s²] at ``frequency`` [Hz]."""
    a = amplitude / G
    return float(7.08 * (a**3 * sperling_weighting(frequency, direction) / frequency) ** 0.1)


def theoretical_acceleration(sc) -> float:
    """Net tread force over the train's mass [m/s²], as Jia et al. state it (no rotary inertia)."""
    return float(tread_forces(sc).sum()) / sum(car_mass(v) for v in sc.vehicles())


def wheel_force(sigma: float, k: ContactConstants, kin: dict, geo: dict, rail: dict) -> dict:
    """The contact kernel on named values (floats): kin xd, z, roll, yaw, yd, zd, rolld, yawd and
    optional spind; geo rise, sin_delta, cos_delta, dr, e; rail z, zd, yd and optional kappa. Returns
    Fx … Mz, N, F_eta and the creepages xi_x, xi_y."""
    out = wheel_kernel(
        float(sigma), k.vector(), kin["z"], kin["roll"], kin["yaw"], kin["xd"], kin["yd"], kin["zd"], kin["rolld"],
        kin["yawd"], kin.get("spind", 0.0), geo["rise"], geo["sin_delta"], geo["cos_delta"], geo["dr"], geo["e"],
        rail["z"], rail["zd"], rail["yd"], rail.get("kappa", 0.0),
    )  # fmt: skip
    return dict(zip(("Fx", "Fy", "Fz", "Mx", "My", "Mz", "N", "F_eta", "xi_x", "xi_y"), out, strict=True))


def realise_gust(sigma, length, mean, train_speed, duration, seed, **kw) -> GustSeries:
    """One seeded realisation of the moving-point gust at a single point of the train."""
    return realise_gusts(sigma, length, mean, train_speed, duration, seed, (0.0,), **kw)[0]


def schema_defaults(root: type[BaseModel] = Scenario) -> dict[str, object]:
    """Every default of the scenario schema, ``{"Model.field": default}`` (JSON-able): model
    hashes cover non-default values only, so a changed default must bump MODEL_VERSION
    (tests/test_store.py compares this with tests/model_defaults.json)."""
    out: dict[str, object] = {}
    seen: set[type] = set()

    def walk(model: type[BaseModel]) -> None:
        if model in seen:
            return
        seen.add(model)
        for name, f in model.model_fields.items():
            if not f.is_required() and not f.exclude:
                d = f.get_default(call_default_factory=True)
                out[f"{model.__name__}.{name}"] = json.loads(
                    json.dumps(d.model_dump() if isinstance(d, BaseModel) else d, default=str)
                )
            stack = [f.annotation]
            while stack:
                a = stack.pop()
                if isinstance(a, type) and issubclass(a, BaseModel):
                    walk(a)
                stack.extend(typing.get_args(a))

    walk(root)
    return dict(sorted(out.items()))
