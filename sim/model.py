"""Assemble the exudyn multibody model of one vehicle in a track-following frame.

:func:`build` composes the named parts of :mod:`sim.parts`: the car's bodies (car body, two
bogie frames, four wheelsets; 6-DOF rigid, Tait–Bryan Rxyz nodes; sim/parts/bodies.py), its
primary and secondary suspension (sim/parts/suspension.py), the wheel–rail contact of every
wheelset in one element (sim/parts/contact.py, the law in sim/contact/law.py), the track frames
of a curve (sim/parts/frames.py), the wind loads on the car bodies (sim/parts/windloads.py, their
values from sim/wind.py), the driveline of traction, braking or the speed hold with the train's
reference motion (sim/parts/driveline.py, sim/motion.py), the connections between the cars of a
train (sim/parts/couplings.py) and the rules that end a run early (sim/parts/monitor.py). A
pre-step function feeds the rails' irregularity and the curve's geometry in, steps the driveline
and the wind loads, and asks the stop rules.

Frame: x forward, y left, z up, origin at rail top on the track centre line below the car
body centre. Wheelsets are numbered from the front (0..3); wheels L then R.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import exudyn as exu
import numpy as np
from exudyn.itemInterface import ObjectGround, SensorNode

from .contact.geometry import ContactTable
from .contact.law import ContactConstants
from .contact.profiles import load_profile
from .contact.setup import ContactModel, PairSpec, contact_model
from .errors import ScenarioError
from .metrics import full_unloading_window
from .motion import Motion, reference_motion
from .params import Scenario
from .parts.bodies import add_car, static_wheel_load
from .parts.contact import RailInputs, add_contact, add_linear_contact, lock_pitch
from .parts.couplings import add_coupling
from .parts.driveline import Driveline
from .parts.frames import TrackFrames
from .parts.links import Links
from .parts.monitor import StopRules
from .parts.suspension import add_primary, add_secondary
from .parts.windloads import WindLoads
from .track import Irregularity, Layout, layout_geometry, realise
from .wind import turbulent_gusts


@dataclass
class Built:
    """An assembled model and what the run and post-processing need of it."""

    mbs: exu.MainSystem
    sc: exu.SystemContainer
    scenario: Scenario
    table: ContactTable
    constants: ContactConstants
    irregularity: Irregularity
    layout: Layout
    ws_x: np.ndarray  # nominal longitudinal positions of the wheelsets [m]
    route_x0: np.ndarray  # route position of each wheelset at t = 0 [m]
    static_wheel_load: float  # [N], the scenario vehicle's (the first car's unless it has its own)
    static_wheel_loads: list[float]  # [N] each car's
    drop: float  # static Hertz approach: bodies start this much below nominal [m]
    ws_nodes: list[int]
    carbody_node: int  # the first car's
    bogie_nodes: list[int]
    car_names: list[str]  # from the front; wheelsets 4i..4i+3 belong to car i
    sensors: dict[str, list[int]]
    motion: Motion  # the train's reference motion along the track
    spin_nodes: list[int]  # one per wheelset when the spins are free (solver.wheelset_spin, a drive), else none
    status: dict = field(default_factory=lambda: {"stop": None})
    keep_alive: list = field(default_factory=list)


def _resolve(base: Path, p: str) -> Path:
    q = Path(p)
    return q if q.is_absolute() else (base / q).resolve()


def contact_setup(sc: Scenario) -> tuple[ContactTable, ContactConstants, float]:
    """Contact table, constants and static wheel load [N] for a scenario."""
    cm = _contact(*_contact_key(sc))
    return cm.table, cm.constants, static_wheel_load(sc.vehicle)


def check_conicity_claim(sc: Scenario) -> float | None:
    """A track's ``conicity_claim`` against the conicity its contact gives the vehicle's wheels: the
    tan γe computed (None: no claim); a claim the pair does not meet is refused (ScenarioError)."""
    claim = sc.track.conicity_claim
    if claim is None:
        return None
    got = equivalent_conicity_of(sc, claim.amplitude)
    if not claim.min <= got <= claim.max:
        raise ScenarioError(
            f"conicity_claim: tan γe at {claim.amplitude * 1e3:g} mm is {got:.3f} with wheel profile "
            f"{sc.vehicle.wheel.profile!r} on track {sc.track.name!r} (EN 15302 integration), outside the claimed "
            f"[{claim.min:g}, {claim.max:g}]; change the claim or the track (gauge, rail inclination)"
        )
    return got


def equivalent_conicity_of(sc: Scenario, amplitude: float = 3e-3) -> float:
    """tan γe [-] at ``amplitude`` ŷ [m] of the scenario's wheelset on its track: EN 15302's integration
    procedure over the Δr of the contact table the simulation uses."""
    return _conicity(_geometry_key(sc), float(amplitude))


def _contact_key(sc: Scenario) -> tuple[str, str, tuple]:
    """The contact model's arguments for a scenario, hashable (the lru caches' key)."""
    v, tr = sc.vehicle, sc.track
    settings = {
        **dict(_geometry_key(sc)[2]),
        "wheel_transverse_radius": float("inf") if v.wheel.transverse_radius == "inf" else v.wheel.transverse_radius,
        "rail_crown_radius": tr.rail_crown_radius,
        "young_modulus": tr.young_modulus,
        "poisson_ratio": tr.poisson_ratio,
        "friction": tr.friction,
        "contact_damping": tr.contact_damping,
        "speed": sc.speed,
        "reference_load": static_wheel_load(v),
    }
    wheel, rail, _ = _geometry_key(sc)
    return wheel, rail, tuple(sorted(settings.items()))


def _geometry_key(sc: Scenario) -> tuple[str, str, tuple]:
    """What the contact geometry (the table, the conicity) depends on, hashable."""
    v, tr = sc.vehicle, sc.track
    geometry = {
        "track_gauge": tr.track_gauge,
        "flange_back_spacing": v.wheel.flange_back_spacing,
        "taping_line_offset": v.wheel.taping_line_offset,
        "wheel_radius": v.geometry.wheel_radius,
        "roll_table": sc.solver.contact_roll == "tabulated",
        "rail_rotation": tr.rail_rotation,
    }
    wheel, rail = str(_resolve(v.base_dir, v.wheel.profile)), str(_resolve(tr.base_dir, tr.rail_profile))
    return wheel, rail, tuple(sorted(geometry.items()))


@lru_cache(maxsize=8)
def _contact(wheel_path: str, rail_path: str, settings: tuple) -> ContactModel:
    """The contact model of a wheel and rail file, kept for the process's next builds (tabulating
    over the roll takes about a second; the tables are read-only)."""
    return contact_model(load_profile(wheel_path, "wheel"), load_profile(rail_path, "rail"), PairSpec(**dict(settings)))


@lru_cache(maxsize=32)
def _conicity(key: tuple, amplitude: float) -> float:
    """tan γe of a contact geometry (:func:`_geometry_key`): the table is the contact model's at any
    load and speed, so a nominal one is built."""
    from .contact.conicity import equivalent_conicity

    wheel, rail, geometry = key
    nominal = {**dict(geometry), "wheel_transverse_radius": float("inf"), "rail_crown_radius": 0.3,
               "young_modulus": 2.1e11, "poisson_ratio": 0.28, "friction": 0.3, "contact_damping": 0.0,
               "speed": 1.0, "reference_load": 1e5}  # fmt: skip
    return equivalent_conicity(_contact(wheel, rail, tuple(sorted(nominal.items()))).table, amplitude, "integration")


def static_drop(table: ContactTable, k: ContactConstants, wheel_load: float) -> float:
    """Static Hertz approach of the wheel load [m]: every body starts this much below nominal."""
    i0 = int(np.argmin(np.abs(table.shift)))
    cos0 = np.cos(table.contact_angle[i0])
    return ((wheel_load / cos0) / k.c_hertz) ** (2.0 / 3.0) / cos0


def build(sc: Scenario, *, floor: bool = False) -> Built:
    """Build the exudyn system for ``sc`` (vehicle with design already applied).

    ``floor=True`` builds the solver's floor for benchmarks only: the same bodies, nodes and
    connectors with every contact and damper law replaced by linear springs and dampers (no
    user functions), linearised about the static state.
    """
    table, k, wheel_load = contact_setup(sc)
    drop = static_drop(table, k, wheel_load)
    scont = exu.SystemContainer()
    mbs = scont.AddSystem()
    mbs.AddObject(ObjectGround())
    links = Links()
    cars, keep, car_loads = _add_cars(mbs, sc, links, table, k, wheel_load, drop, floor)
    wheelsets = [w for car in cars for w in car.wheelsets]
    ws_nodes = [n for _, n in wheelsets]
    ws_x = np.concatenate([car.ws_x for car in cars])
    lock_pitch(mbs, ws_nodes)
    rails = RailInputs.zeros(len(ws_nodes), sc.speed)
    motion = reference_motion(sc)
    driveline = Driveline(mbs, sc, cars, len(ws_nodes), motion, floor=floor)
    if floor:
        add_linear_contact(mbs, wheelsets, ws_x, sc.vehicle.geometry.wheel_radius, table, k, wheel_load, drop)
    else:
        keep += add_contact(mbs, ws_nodes, table, k, drop, rails, spin=driveline.nodes)

    route_x0, irr, layout = _route(sc, ws_x, motion)
    wind = _wind_loads(mbs, sc, cars, ws_x, motion, layout)
    curve = None if layout.straight else _track_frames(mbs, cars, links, ws_x, motion)
    built = Built(
        mbs=mbs,
        sc=scont,
        scenario=sc,
        table=table,
        constants=k,
        irregularity=irr,
        layout=layout,
        ws_x=ws_x,
        route_x0=route_x0,
        static_wheel_load=wheel_load,
        static_wheel_loads=car_loads,
        drop=drop,
        ws_nodes=ws_nodes,
        carbody_node=cars[0].carbody[1],
        bogie_nodes=[n for car in cars for _, n in car.bogies],
        car_names=[name for name, _ in sc.cars()],
        sensors=_add_sensors(mbs, cars, ws_nodes, driveline.nodes),
        motion=motion,
        spin_nodes=driveline.nodes,
        keep_alive=keep,
    )
    prestep = _prestep(built, rails, driveline, curve, wind, len(cars))
    mbs.SetPreStepUserFunction(prestep)
    built.keep_alive.append(prestep)
    mbs.Assemble()
    prestep(mbs, 0.0)
    return built


def _route(sc: Scenario, ws_x: np.ndarray, motion):
    """The track along the route the run covers: each wheelset's start position on it [m] (the rearmost
    at 0), the irregularity realised over its length (faded in over the track's fade-in length from the
    leading wheelset's start) and the curve layout at the scenario's speed, starting there too."""
    route_x0 = ws_x - ws_x.min()
    length = route_x0.max() + float(motion.distance(sc.solver.end_time)) + 50.0
    irr = realise(
        sc.track.irregularity,
        length,
        fade_start=route_x0.max(),
        fade_length=sc.track.fade_in_length,
        base_dir=sc.track.base_dir,
        kick=sc.track.lateral_kick,
    )
    curve_spec = sc.track.layout.for_speed(sc.speed) if sc.track.layout is not None else None
    return route_x0, irr, layout_geometry(curve_spec, length, start=float(route_x0.max()))


def _track_frames(mbs, cars, links: Links, ws_x: np.ndarray, motion) -> TrackFrames:
    """The moving track frames of a curved route: every body's frame, the wheelsets' and car bodies'."""
    frames = [f for car in cars for f in car.frames]
    ws_frames = np.array([car.frame_index("wheelset", i) for car in cars for i in range(4)])
    cb_frames = [car.frame_index("carbody") for car in cars]
    return TrackFrames(mbs, frames, links.items, float(ws_x.min()), motion, ws_frames, cb_frames)


def _add_cars(mbs, sc: Scenario, links: Links, table, k, wheel_load: float, drop: float, floor: bool):
    """Every car from the front with its primary and secondary suspension and the couplings between
    them; returns the cars, the objects to keep alive and each car's static wheel load [N]. The
    contact's reference is the scenario vehicle's static approach; a car of its own weight starts
    lifted onto its own approach, at rest."""
    v = sc.vehicle
    couplings = sc.train.couplings if sc.train is not None else []
    car_loads = [wheel_load if vi is v else static_wheel_load(vi) for vi in sc.vehicles()]  # [N] per car
    cars, keep, x0 = [], [], 0.0
    for i, (vi, load_i) in enumerate(zip(sc.vehicles(), car_loads, strict=True)):
        lift = 0.0 if vi is v else drop - static_drop(table, k, load_i)
        car = add_car(mbs, vi, drop=drop, x0=x0, frame0=7 * i, lift=lift)
        add_primary(mbs, car, links)
        keep += add_secondary(mbs, car, links, damper_mass=sc.solver.damper_mass, drop=drop, floor=floor, lift=lift)
        if i > 0:
            keep += add_coupling(mbs, couplings[i - 1], cars[-1], car, links)
        cars.append(car)
        if i < len(couplings):
            x0 -= couplings[i].centre_distance
    return cars, keep, car_loads


def _wind_loads(mbs, sc: Scenario, cars, ws_x: np.ndarray, motion, layout) -> WindLoads:
    """Each car's aerodynamic loads: its wind, a gust timed by track position when it says so, and
    the turbulent field's gust at the car's place in the train."""
    car_winds = [w for _, w in sc.cars()]
    route_x0_max = float(ws_x.max() - ws_x.min())
    cb_route = [car.frames[0].x - float(ws_x.min()) for car in cars]  # each car body's route position at t = 0 [m]
    gust_starts = [
        None
        if w.history.start_position is None
        else motion.time_at(w.history.start_position + route_x0_max - x, sc.solver.end_time)
        for w, x in zip(car_winds, cb_route, strict=True)
    ]
    turbulence = turbulent_gusts(car_winds, [cb_route[0] - x for x in cb_route], sc)  # one field, cars behind the head
    wind = WindLoads(mbs, cars, car_winds, gust_starts, turbulence)
    wind.hold_when_steady(motion.constant, layout.straight)
    return wind


def _add_sensors(mbs, cars, ws_nodes: list[int], spin_nodes: list[int]) -> dict[str, list[int]]:
    """The sensors the post-processing reads (every step; it resamples): wheelset coordinates and
    velocities, spins, car-body and bogie-frame coordinates and accelerations."""
    ot = exu.OutputVariableType

    def node_sensor(node: int, kind) -> int:
        return mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True, outputVariableType=kind))

    sensors: dict[str, list[int]] = {"ws_q": [], "ws_v": []}
    for node in ws_nodes:  # interleaved, as the sensors were always numbered
        sensors["ws_q"].append(node_sensor(node, ot.Coordinates))
        sensors["ws_v"].append(node_sensor(node, ot.Coordinates_t))
    sensors["spin_v"] = [node_sensor(n, ot.Coordinates_t) for n in spin_nodes]
    sensors["cb_q"] = [node_sensor(car.carbody[1], ot.Coordinates) for car in cars]
    sensors["cb_a"] = [node_sensor(car.carbody[1], ot.Coordinates_tt) for car in cars]
    sensors["bg_q"] = [node_sensor(b[1], ot.Coordinates) for car in cars for b in car.bogies]
    sensors["bg_a"] = [node_sensor(b[1], ot.Coordinates_tt) for car in cars for b in car.bogies]
    return sensors


def _prestep(built: Built, rails: RailInputs, driveline, curve, wind: WindLoads, n_cars: int):
    """The function exudyn calls before every step: the rails and the drive at the step's end, the
    curve's frames, the stop rules on the last converged state, the wind loads."""
    sc, irr, route_x0, motion, ws_nodes = (
        built.scenario,
        built.irregularity,
        built.route_x0,
        built.motion,
        built.ws_nodes,
    )
    slowest = float(min(motion.speed(0.0), motion.speed(sc.solver.end_time)))
    hold = full_unloading_window(sc.postprocess, sc.solver.output_rate, slowest or sc.speed, sc.solver.end_time)
    rules = StopRules(sc, built.table, built.drop, len(ws_nodes), hold=hold, car_names=built.car_names)
    current, start_of_step = exu.ConfigurationType.Current, exu.ConfigurationType.StartOfStep
    known: list = []  # once assembled: the system data, the wheelsets' places in its coordinates, the x rates
    rails_time = [None]  # the time rails.now was last set for [s]
    at_state = np.empty_like(rails.now)  # the rails at the state's time
    no_turn = [0.0] * n_cars
    layout = built.layout

    def prestep(mbs, t):
        # the state read here is the last converged one, at the start of the step that ends at t:
        # the checks compare it with the rails at that time (those the previous call set, unless the
        # step was retried), the contact gets the rails at t
        if not known:
            data = mbs.systemData
            index = np.array([[mbs.GetNodeODE2Index(n) + k for k in range(6)] for n in ws_nodes])
            x_index = np.ascontiguousarray(index[:, 0])
            known.extend([data, index, lambda: data.GetODE2Coordinates_t(configuration=current)[x_index]])
        data, index, x_rate = known
        t_state = data.GetTime(start_of_step) if t > 0.0 else 0.0
        qs = data.GetODE2Coordinates(configuration=current)[index]
        if rails_time[0] == t_state:
            at_state[:] = rails.now
        else:
            at_state[:] = irr.at(route_x0 + motion.distance(t_state))[0]
        speed = float(motion.speed(t))
        irr.into(route_x0, float(motion.distance(t)), speed, rails.now, rails.rate)
        rails.speed[0] = speed
        rails_time[0] = t
        driveline.step(mbs, t, qs, x_rate)
        headings = no_turn  # of the track at each car body since the approach [rad]
        if curve is not None:
            rails.curvature[:], headings = curve.update(layout, t)
        stop = rules.check(t_state, qs, at_state)
        if stop is not None:
            built.status["stop"] = stop
            return False
        wind.step(mbs, t, speed, headings)
        return True

    return prestep


def release(built: Built) -> None:
    """Free a built system once its results are read: exudyn's C++ system holds the Python user
    functions (pre-step, contact, laws) and they hold the system, a cycle Python's garbage collector
    cannot see, so without this every run's system and its stored sensor data stayed in the worker
    (measured: 27 MB per 20 s run at 1 ms, 9.7 GB after 360 runs in one worker)."""
    built.mbs.SetPreStepUserFunction(0)
    built.sc.Reset()
    built.keep_alive.clear()


def solver_settings(sc: Scenario) -> exu.SimulationSettings:
    """Implicit generalized-alpha with modified Newton (the settings measured for this model:
    docs/benchmarks.md, 'One simulation')."""
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime = sc.solver.end_time
    ti.numberOfSteps = int(round(sc.solver.end_time / sc.solver.step))
    ti.generalizedAlpha.spectralRadius = sc.solver.spectral_radius
    ti.newton.useModifiedNewton = True
    ti.newton.relativeTolerance = sc.solver.relative_tolerance
    ti.newton.absoluteTolerance = sc.solver.absolute_tolerance
    ti.verboseMode = 0
    s.solution.file.write = False
    s.solution.sensors.writePeriod = sc.solver.step
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    return s
