"""The simulated aircraft flown by the autopilot: JSBSim at its native 120 Hz plus our
autopilot, engine failures and commanded turns. No ROS."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from oei_advisor.sim.autopilot import Autopilot, Sensors, Targets, wrap_pi
from oei_advisor.sim.jsbsim_model import AIRCRAFT, ENGINE_COUNT, InitialConditions, Jsbsim737

ROLL_OUT_LEAD_RAD = math.radians(4.0)


@dataclass
class Turn:
    """A turn of ``heading_change_rad`` (signed, + right) at ``bank_rad`` magnitude."""

    heading_change_rad: float
    bank_rad: float
    target_heading_rad: float = float("nan")
    last_heading_rad: float = float("nan")
    turned_rad: float = 0.0           # accumulated in the turn's direction (no wrap ambiguity)


@dataclass
class SimulatedFlight:
    ic: InitialConditions = field(default_factory=InitialConditions)
    oei_bank_rad: float = math.radians(5.0)
    lateral_mode: str = "zero_sideslip"
    aircraft: str = AIRCRAFT          # the calibrated 737-300; "737" = JSBSim's stock 737

    def __post_init__(self) -> None:
        self.sim = Jsbsim737(self.ic, aircraft=self.aircraft)
        self.autopilot = Autopilot()
        s = self.sim.state()
        altitude_m = self.sim.autopilot_inputs()[0]
        self.targets = Targets(altitude_m=altitude_m, tas_mps=s.true_airspeed_mps,
                               heading_rad=s.heading_rad, oei_bank_rad=self.oei_bank_rad,
                               lateral_mode=self.lateral_mode)
        self.turn: Turn | None = None
        self.last_commands = None
        throttle = self.sim.fdm["fcs/throttle-cmd-norm[0]"]
        self.autopilot.throttle_trim = throttle
        # start the pitch loop at the trimmed attitude (its integrator carries the trim pitch):
        # from zero it took seconds to wind up and the aircraft sank 70 ft at the start
        self.autopilot.start_pitch_trim(s.pitch_rad)

    @property
    def time_s(self) -> float:
        return self.sim.fdm["simulation/sim-time-sec"]

    @property
    def dt_s(self) -> float:
        return self.sim.dt_s

    def live_side_sign(self) -> int:
        left_out, right_out = self.sim.failed[0], self.sim.failed[1]
        if left_out == right_out:
            return 0
        return -1 if right_out else 1

    def fail_engine(self, index: int, failed: bool = True) -> None:
        self.sim.set_engine_failed(index, failed)

    def start_turn(self, heading_change_rad: float, bank_rad: float) -> None:
        heading = self.sim.state().heading_rad
        target = (heading + heading_change_rad) % (2 * math.pi)
        self.turn = Turn(heading_change_rad, abs(bank_rad), target, heading)

    def step(self) -> Sensors:
        """One 1/120 s step: read, fly, advance. Returns what the autopilot read."""
        s = Sensors(*self.sim.autopilot_inputs(), live_side_sign=self.live_side_sign())
        t = self.targets
        if self.turn is not None:
            turn = self.turn
            direction = math.copysign(1.0, turn.heading_change_rad)
            turn.turned_rad += wrap_pi(s.heading_rad - turn.last_heading_rad) * direction
            turn.last_heading_rad = s.heading_rad
            remaining = abs(turn.heading_change_rad) - turn.turned_rad
            # roll out a few degrees early; the heading hold takes the rest
            if remaining < ROLL_OUT_LEAD_RAD:
                t.heading_rad = self.turn.target_heading_rad
                t.bank_rad = None
                self.turn = None
            else:
                t.bank_rad = direction * self.turn.bank_rad
        cmd = self.autopilot.update(s, t, self.dt_s)
        throttle = tuple(0.0 if self.sim.failed[i] else cmd.throttle for i in range(ENGINE_COUNT))
        self.sim.set_controls(cmd.elevator, cmd.aileron, cmd.rudder, throttle)
        self.last_commands = cmd
        self.sim.step()
        return s

    @property
    def turning(self) -> bool:
        return self.turn is not None
