"""Steady level turns of the simulated aircraft, flown closed loop: the evidence the turn
advice is held to (issue 22).

Each turn is set up as :mod:`oei_advisor.sim.steady` sets up straight flight (JSBSim's trim at
the condition, the engine stopped, trimmed again), then flown by the project's autopilot at
the bank asked for, zero sideslip (the rudder loop), the altitude and the trimmed speed held
(elevator and autothrottle), for ``settle_s``; the controls are averaged over the last
``average_s``. Nothing of the advisor's model is used: the controls are what JSBSim's
aircraft needs (its own rate derivatives, body axes, inertia and engine).

A turn is *held* when, over the averaging window, the bank is within 0.5° of the target, the
sideslip within 0.2°, the altitude within 5 m, the throttle below its stop, α short of the
stock lift table's peak and each control within the aircraft file's limit. What stopped it
is named (``limit``). SI throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import jsbsim
import numpy as np

from oei_advisor.aircraft.loader import ControlLimits, load_aircraft
from oei_advisor.sim.autopilot import Autopilot, Sensors, Targets
from oei_advisor.sim.jsbsim_model import AIRCRAFT, ENGINE_COUNT, InitialConditions, Jsbsim737

SETTLE_S = 40.0
AVERAGE_S = 5.0
BANK_TOLERANCE_RAD = math.radians(0.5)
SIDESLIP_TOLERANCE_RAD = math.radians(0.2)
ALTITUDE_TOLERANCE_M = 5.0
THROTTLE_STOP = 0.995
# the stock lift table's peak (CL 1.2) is at 0.23 rad; within 0.02 of it the turn is at the stall
STALL_ALPHA_RAD = 0.21


@dataclass(frozen=True)
class SteadyTurnPoint:
    altitude_m: float
    mach: float
    tas_mps: float
    gross_mass_kg: float
    engine_out: int                  # index of the stopped engine
    bank_rad: float                  # mean, signed (+ right)
    turn_rate_radps: float           # heading rate
    rudder_rad: float
    aileron_rad: float
    sideslip_rad: float
    angle_of_attack_rad: float
    throttle: float                  # the live engine's, normalised
    limit: str                       # "" when held; else what stopped it

    @property
    def held(self) -> bool:
        return self.limit == ""


class SteadyTurns:
    """One JSBSim aircraft, set up again for each turn."""

    def __init__(self, aircraft: str = AIRCRAFT, limits: ControlLimits | None = None,
                 fuel_mass_kg: float = 8_000.0, settle_s: float = SETTLE_S,
                 average_s: float = AVERAGE_S, source: str | Path | None = None) -> None:
        self.aircraft = aircraft
        self.limits = limits or load_aircraft().limits
        self.fuel_mass_kg = fuel_mass_kg
        self.settle_s = settle_s
        self.average_s = average_s
        self.source = source
        self._sim: Jsbsim737 | None = None

    def _setup(self, altitude_m: float, mach: float, mass_kg: float, engine_out: int
               ) -> Jsbsim737 | None:
        ic = InitialConditions(altitude_m=altitude_m, mach=mach, gross_mass_kg=mass_kg,
                               fuel_mass_kg=min(self.fuel_mass_kg, mass_kg * 0.2))
        if self._sim is None:
            self._sim = Jsbsim737(InitialConditions(), aircraft=self.aircraft,
                                  source=self.source)
        sim = self._sim
        for i, failed in enumerate(sim.failed):
            if failed:
                sim.set_engine_failed(i, False)
        # the last turn's commands would stay summed with the trim JSBSim finds now, and the
        # autopilot, starting from its own, would step the elevator: a dive (seen: 2,200 m)
        sim.set_controls(0.0, 0.0, 0.0, (0.7,) * ENGINE_COUNT)
        try:
            sim.initialise(ic)
            sim.set_engine_failed(engine_out, True)
            sim.step(2)
            sim.trim()
        except jsbsim.TrimFailureError:
            return None
        return sim

    def point(self, altitude_m: float, mach: float, mass_kg: float, engine_out: int,
              bank_rad: float) -> SteadyTurnPoint | None:
        """The turn at ``bank_rad`` (signed), or None where JSBSim cannot trim the straight
        flight it starts from."""
        sim = self._setup(altitude_m, mach, mass_kg, engine_out)
        if sim is None:
            return None
        start = sim.state()
        live = 1 - engine_out
        ap = Autopilot()
        ap.throttle_trim = sim.fdm[f"fcs/throttle-cmd-norm[{live}]"]
        ap.start_pitch_trim(start.pitch_rad)
        altitude = sim.autopilot_inputs()[0]
        targets = Targets(altitude_m=altitude, tas_mps=start.true_airspeed_mps,
                          heading_rad=start.heading_rad, bank_rad=bank_rad)
        sign = 1 if engine_out == 1 else -1      # live engine on the left: -1
        steps = round(self.settle_s / sim.dt_s)
        window = round(self.average_s / sim.dt_s)
        rows = np.empty((window, 9))
        for k in range(steps + window):
            s = Sensors(*sim.autopilot_inputs(), live_side_sign=-sign)
            cmd = ap.update(s, targets, sim.dt_s)
            throttle = tuple(0.0 if sim.failed[i] else cmd.throttle
                             for i in range(ENGINE_COUNT))
            sim.set_controls(cmd.elevator, cmd.aileron, cmd.rudder, throttle)
            sim.step()
            if k >= steps:
                f = sim.fdm
                rows[k - steps] = (
                    s.altitude_m, s.roll_rad, s.sideslip_rad, f["fcs/rudder-pos-rad"],
                    0.5 * (f["fcs/left-aileron-pos-rad"] - f["fcs/right-aileron-pos-rad"]),
                    cmd.throttle, f["velocities/psidot-rad_sec"], f["aero/alpha-rad"],
                    s.tas_mps)
        mean = rows.mean(axis=0)
        end = sim.state()
        lim = self.limits
        checks = (("stall", mean[7] > STALL_ALPHA_RAD),
                  ("thrust", rows[:, 5].max() >= THROTTLE_STOP),
                  ("rudder", abs(mean[3]) > lim.rudder_rad),
                  ("aileron", abs(mean[4]) > lim.aileron_rad),
                  ("bank", np.abs(rows[:, 1] - bank_rad).max() > BANK_TOLERANCE_RAD),
                  ("sideslip", np.abs(rows[:, 2]).max() > SIDESLIP_TOLERANCE_RAD),
                  ("altitude", np.abs(rows[:, 0] - altitude).max() > ALTITUDE_TOLERANCE_M))
        limit = next((name for name, bad in checks if bad), "")
        return SteadyTurnPoint(
            altitude_m=end.pressure_altitude_m, mach=end.mach, tas_mps=float(mean[8]),
            gross_mass_kg=end.gross_mass_kg, engine_out=engine_out, bank_rad=float(mean[1]),
            turn_rate_radps=float(mean[6]), rudder_rad=float(mean[3]),
            aileron_rad=float(mean[4]), sideslip_rad=float(mean[2]),
            angle_of_attack_rad=float(mean[7]), throttle=float(mean[5]), limit=limit)

    def slowest(self, altitude_m: float, mass_kg: float, engine_out: int, bank_rad: float,
                fast_mach: float, slow_mach: float, resolution_mach: float = 0.002
                ) -> tuple[float, str]:
        """The slowest Mach at which the turn is held, by bisection between ``fast_mach``
        (held) and ``slow_mach`` (not held), and what stops it just below. (NaN, "") when the
        bracket does not hold: the turn is not held at ``fast_mach`` or is at ``slow_mach``."""
        fast = self.point(altitude_m, fast_mach, mass_kg, engine_out, bank_rad)
        slow = self.point(altitude_m, slow_mach, mass_kg, engine_out, bank_rad)
        if fast is None or not fast.held or (slow is not None and slow.held):
            return float("nan"), ""
        hi, lo = fast_mach, slow_mach
        limit = slow.limit if slow is not None else "trim"
        while hi - lo > resolution_mach:
            mid = 0.5 * (hi + lo)
            p = self.point(altitude_m, mid, mass_kg, engine_out, bank_rad)
            if p is not None and p.held:
                hi = mid
            else:
                lo, limit = mid, p.limit if p is not None else "trim"
        return hi, limit
