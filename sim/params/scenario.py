"""A scenario: the vehicle (or a train), the track, the wind, the speed or its drive or run-down,
the solver; and every default of the schema (model hashes cover non-default values only)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from ..motion import reference_motion
from ..units import kmh
from .quantities import Force, Speed, Strict, Time
from .solver import Postprocess, Solver
from .track import Track
from .train import Train
from .vehicle import Vehicle
from .wind import Wind

MIN_DRIVE_SPEED = 5.0  # [m/s]: creepages divide by the speed; a drive may not slow the train below it


class Drive(Strict):
    """Traction or braking (Jia et al. 2023: constant forces at the wheel treads), applied from
    ``start_time``, rising linearly over ``ramp_time``. With a drive the train speed is no longer
    constant: ``scenario.speed`` is the speed at t = 0, every wheelset spins freely (its own
    degree of freedom, driven or braked through the treads' creep forces) and the track frame
    follows the train's reference motion (sim/motion.py)."""

    mode: Literal["traction", "braking"]
    force: Force = Field(
        gt=0,
        description="traction: tread force on each motored wheelset [N]; braking: total over the train, "
        "spread evenly over all its wheelsets [N]",
    )
    start_time: Time = Field("0 s", ge=0)
    ramp_time: Time = Field("0 s", ge=0)


class RunDown(Strict):
    """A run-down at falling speed, the way a nonlinear critical speed is found (Polach, "On
    non-linear methods of bogie stability assessment using computer simulations", Proc. IMechE F
    220, 2006): ``scenario.speed`` held until ``start_time``, then falling linearly to ``end_speed``
    at ``solver.end_time``. A vehicle kicked onto its hunting limit cycle at the start stays on it as
    the speed falls, through the speeds where running straight is stable too, until the cycle itself
    ends at the fold of the bifurcation: the run-down follows the cycle's branch down to its lowest
    speed, the nonlinear critical speed. The speed is prescribed, as on a roller rig: no
    longitudinal inertia force of the deceleration acts (ASSUMPTION: the run-down changes the
    lateral dynamics only through the speed; a deceleration of a few m/s² braked through the treads
    would saturate their creep)."""

    end_speed: Speed = Field(gt=0)
    start_time: Time = Field("1 s", ge=0)


class Scenario(Strict):
    """Everything that determines one simulation except the design vector."""

    vehicle: Vehicle
    track: Track
    wind: Wind
    speed: Speed = Field(gt=0)
    solver: Solver
    postprocess: Postprocess = Postprocess()
    train: Train | None = Field(None, description="a train of cars; default: one car")
    drive: Drive | None = Field(None, description="traction or braking; default: constant speed")
    run_down: RunDown | None = Field(None, description="a prescribed fall of speed (critical speed); default: none")

    @model_validator(mode="after")
    def _run_down(self):
        r = self.run_down
        if r is None:
            return self
        if self.drive is not None:
            raise ValueError("run_down: a prescribed fall of speed and a drive exclude each other; give one")
        if not MIN_DRIVE_SPEED <= r.end_speed < self.speed:
            raise ValueError(
                f"run_down.end_speed {kmh(r.end_speed):.0f} km/h: allowed [{kmh(MIN_DRIVE_SPEED):.0f}, "
                f"{kmh(self.speed):.0f}) km/h (below the starting speed, and rolling)"
            )
        if not r.start_time < self.solver.end_time:
            raise ValueError(
                f"run_down.start_time {r.start_time:g} s must come before solver.end_time {self.solver.end_time:g} s"
            )
        return self

    @model_validator(mode="after")
    def _cars_share_running_gear(self):
        for car in self.train.cars if self.train is not None else ():
            v = car.vehicle
            if v is None:
                continue
            same = ("geometry", "wheel", "wheelset")  # one contact table, spin inertia and running gear
            bad = [
                f
                for f in same
                if getattr(v, f).model_dump(exclude={"profile"})
                != getattr(self.vehicle, f).model_dump(exclude={"profile"})
            ]  # the profile files compared where they lie
            if (v.base_dir / v.wheel.profile).resolve() != (
                self.vehicle.base_dir / self.vehicle.wheel.profile
            ).resolve():
                bad.append("wheel profile file")
            if bad:
                raise ValueError(
                    f"train car {car.name!r}: its vehicle's {' and '.join(bad)} differ from the scenario vehicle's; "
                    "every car shares the wheelsets, wheel profile and running-gear geometry (give a vehicle that "
                    "differs in its car body, bogie frames and suspension only)"
                )
        return self

    @model_validator(mode="after")
    def _one_turbulent_field(self):
        """The cars of a train meet one turbulent field: their turbulent winds must describe the same one."""
        cars = [(name, w) for name, w in self.cars() if w.history.kind == "turbulent"]
        keys = ("mean_speed", "reference_speed", "turbulence_intensity", "length_scale", "seed", "spectrum",
                "coherence_decay", "admittance_length")  # fmt: skip
        field = lambda w: ({k: getattr(w.history, k) for k in keys}, w.ramp_time)  # noqa: E731
        for name, w in cars[1:]:
            if field(w) != field(cars[0][1]):
                raise ValueError(
                    f"train car {name!r}: its turbulent wind {field(w)} differs from car {cars[0][0]!r}'s "
                    f"{field(cars[0][1])}; the cars of a train meet one turbulent field (mean speed, intensity, "
                    "length scale, seed, coherence decay, admittance and ramp shared; a car's wind may differ in its "
                    "scale or coefficients)"
                )
        return self

    @model_validator(mode="after")
    def _keeps_rolling(self):
        if self.drive is not None:
            end = reference_motion(self).speed(self.solver.end_time)
            if end < MIN_DRIVE_SPEED:
                raise ValueError(
                    f"drive: {self.drive.mode} with {self.drive.force / 1e3:g} kN from {kmh(self.speed):.0f} km/h "
                    f"would slow the train to {kmh(end):.0f} km/h by t = {self.solver.end_time:g} s; the contact "
                    f"law needs it rolling (at least {kmh(MIN_DRIVE_SPEED):.0f} km/h): shorten solver.end_time "
                    "or lower the force"
                )
        return self

    def motored(self) -> list[bool]:
        """Whether each car (from the front) takes traction; one car without a train is motored."""
        return [True] if self.train is None else [c.motored for c in self.train.cars]

    def vehicles(self) -> list[Vehicle]:
        """Every car's vehicle from the front (the scenario's where a car gives none)."""
        if self.train is None:
            return [self.vehicle]
        return [c.vehicle or self.vehicle for c in self.train.cars]

    def winds(self) -> list[Wind]:
        """The scenario's wind and every car's own, as given (a car's own replaces it for that car)."""
        return [self.wind] + [c.wind for c in (self.train.cars if self.train is not None else ()) if c.wind]

    def cars(self) -> list[tuple[str, Wind]]:
        """(name, wind) of every car from the front; one car named 'car' without a train."""
        if self.train is None:
            return [("car", self.wind)]
        return [(c.name, c.wind or self.wind) for c in self.train.cars]
