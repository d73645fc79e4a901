"""A small autopilot for the simulated 737: altitude hold, heading hold and turns at a
commanded bank, autothrottle, rudder for zero sideslip, and the OEI bank toward the live engine.

Pure Python and deterministic: ``update(sensors, dt)`` returns normalised commands. Cascaded
PI/PD loops; every integrator is clamped (anti-windup) and every output saturated.

With one engine out there are two lateral modes:

* ``zero_sideslip`` (default): the rudder zeroes the sideslip and the wings carry the bank the
  forces need. The commanded bank toward the live engine is the feed-forward of the heading
  loop, whose integrator settles the straight-flight bank where the side forces balance: with
  zero sideslip a steady 5° bank is not possible in straight flight (its weight component would
  turn the aircraft).
* ``bank``: the wings are held at the commanded bank toward the live engine and the rudder
  holds the heading; the sideslip is whatever balances the forces (the thesis's §5.3 case).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

LATERAL_MODES = ("zero_sideslip", "bank")


def _clamp(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


def wrap_pi(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


@dataclass
class Sensors:
    """What the autopilot reads (SI)."""

    altitude_m: float
    vertical_speed_mps: float
    tas_mps: float
    pitch_rad: float
    pitch_rate_radps: float
    roll_rad: float
    roll_rate_radps: float
    heading_rad: float
    yaw_rate_radps: float
    sideslip_rad: float
    live_side_sign: int = 0          # +1 live engine on the right, -1 on the left, 0 all running


@dataclass
class Targets:
    altitude_m: float
    tas_mps: float
    heading_rad: float
    bank_rad: float | None = None    # a turn at this bank (signed, + right); None = heading hold
    oei_bank_rad: float = math.radians(5.0)   # magnitude, toward the live engine
    lateral_mode: str = "zero_sideslip"


@dataclass
class Commands:
    elevator: float
    aileron: float
    rudder: float
    throttle: float


@dataclass
class Gains:
    # altitude -> vertical speed -> pitch -> elevator
    k_alt_per_s: float = 0.12
    max_vs_mps: float = 8.0
    k_vs_rad_per_mps: float = 0.012
    ki_vs_rad_per_m: float = 0.004
    # the integrator carries the trim pitch: at 60 t one engine out at the endurance speed
    # (10,000 ft, 225-235 kt) the calibrated 737-300 flies level at 0.15-0.17 rad; a 0.15 clamp
    # left the loop short of it and the altitude sagged by 250 ft (issue 13)
    max_pitch_int_rad: float = 0.25
    k_pitch: float = 3.0
    k_q: float = 1.2
    k_turn_pitch_rad: float = 0.5
    # heading -> bank -> aileron
    k_heading: float = 1.2
    ki_heading_per_s: float = 0.06
    max_heading_int_rad: float = math.radians(12.0)
    max_bank_rad: float = math.radians(30.0)
    k_bank: float = 2.0
    k_p: float = 1.5
    ki_bank_per_s: float = 0.25
    max_bank_int: float = 0.4
    speed_protection_margin_mps: float = 6.0
    k_speed_protection_per_s: float = 0.6
    # "not gaining speed": below 0.01 m/s². At 0.05 the one-engine acceleration to the
    # best-range speed (0.02-0.08 m/s² at MCT) counted as stuck: the aircraft dived 570 ft and
    # climbed back, and took longer (900 s) than accelerating level (500 s) (issue 13)
    speed_protection_min_accel_mps2: float = 0.01
    accel_filter_s: float = 2.0
    trend_filter_s: float = 10.0      # the speed protection judges "not gaining" over ~10 s
    # speed -> throttle
    # tuned (issue 13) on the calibrated 737-300 one engine out at its endurance speed, where
    # the drag curve is flat and 0.05/0.01 let the speed swing ±1.5 m/s over ~100 s: with
    # these the speed holds within 0.1 m/s
    k_speed_per_mps: float = 0.2
    ki_speed_per_m: float = 0.02
    # acceleration feedback (speed damping): one engine at idle decelerates at 0.6 m/s², and a
    # loop on the speed error alone brought the thrust back too late (a 12 kt undershoot)
    k_accel_per_mps2: float = 0.5
    # the speed reference the autothrottle tracks slews to a new target at most this fast (as
    # an airliner's autothrottle does): a step down of 25 m/s flown at idle ran through the
    # target and left the aircraft 6 m/s slow on the back of the drag curve
    max_speed_ref_rate_mps2: float = 0.2
    # sideslip -> rudder; heading -> rudder (bank mode)
    k_beta: float = 4.0
    ki_beta_per_s: float = 2.0
    max_rudder_int: float = 0.8
    k_yaw_damper: float = 1.0
    k_rudder_heading: float = 3.0
    ki_rudder_heading_per_s: float = 0.3


@dataclass
class Autopilot:
    gains: Gains = field(default_factory=Gains)
    throttle_trim: float = 0.6
    _i_vs: float = 0.0
    _i_heading: float = 0.0
    _i_bank: float = 0.0
    _i_speed: float = 0.0
    _i_rudder: float = 0.0
    _last_tas: float = float("nan")
    _speed_ref: float = float("nan")
    _trend_mps2: float = 0.0
    _accel_mps2: float = 0.0
    bank_command_rad: float = 0.0
    vertical_speed_command_mps: float = 0.0

    def start_pitch_trim(self, pitch_rad: float) -> None:
        """Start the altitude loop's integrator at a trimmed pitch attitude."""
        self._i_vs = _clamp(pitch_rad, -self.gains.max_pitch_int_rad,
                            self.gains.max_pitch_int_rad)

    def update(self, s: Sensors, t: Targets, dt: float) -> Commands:
        """One control step: elevator, aileron, rudder and throttle for the targets."""
        if t.lateral_mode not in LATERAL_MODES:
            raise ValueError(f"lateral mode {t.lateral_mode!r} not in {LATERAL_MODES}")
        if not math.isfinite(self._speed_ref):
            self._speed_ref = t.tas_mps        # the first target is taken as it is
        elevator = self._elevator(s, t, dt)
        throttle = self._throttle(s, t, dt)
        aileron = self._aileron(s, t, dt)
        rudder = self._rudder(s, t, dt)
        return Commands(_clamp(elevator, -1, 1), _clamp(aileron, -1, 1), _clamp(rudder, -1, 1),
                        throttle)

    def _elevator(self, s: Sensors, t: Targets, dt: float) -> float:
        """Altitude hold through vertical speed and pitch attitude, with speed protection."""
        g = self.gains
        vs_cmd = _clamp(g.k_alt_per_s * (t.altitude_m - s.altitude_m), -g.max_vs_mps, g.max_vs_mps)
        # speed protection: too slow and not gaining speed -> give up height for speed (the
        # drift-down when one engine cannot hold the altitude). Accelerating toward a new,
        # higher target is not a reason to descend.
        if math.isfinite(self._last_tas):
            raw = (s.tas_mps - self._last_tas) / dt if dt > 0 else 0.0
            self._accel_mps2 += (raw - self._accel_mps2) * min(dt / g.accel_filter_s, 1.0)
            self._trend_mps2 += (raw - self._trend_mps2) * min(dt / g.trend_filter_s, 1.0)
        self._last_tas = s.tas_mps
        # against the slewed reference, not the target: when the target steps up, the speed
        # is not yet "too slow" (a jump of 35 m/s read as a 29 m/s deficit at zero acceleration
        # commanded an 18 m/s descent at once, and the pitch loop then hunted for 500 s)
        deficit = self._speed_ref - s.tas_mps - g.speed_protection_margin_mps
        if deficit > 0 and self._trend_mps2 < g.speed_protection_min_accel_mps2:
            vs_cmd = min(vs_cmd, -g.k_speed_protection_per_s * deficit)
        self.vertical_speed_command_mps = vs_cmd
        vs_err = vs_cmd - s.vertical_speed_mps
        self._i_vs = _clamp(self._i_vs + g.ki_vs_rad_per_m * vs_err * dt, -g.max_pitch_int_rad,
                            g.max_pitch_int_rad)
        # a bank needs more lift: pitch up with the load-factor increment (feed-forward)
        turn_comp = g.k_turn_pitch_rad * (1.0 / max(math.cos(s.roll_rad), 0.5) - 1.0)
        pitch_cmd = _clamp(g.k_vs_rad_per_mps * vs_err + self._i_vs + turn_comp, -0.25, 0.30)
        # elevator positive = trailing edge down = nose down
        return -(g.k_pitch * (pitch_cmd - s.pitch_rad) - g.k_q * s.pitch_rate_radps)

    def _throttle(self, s: Sensors, t: Targets, dt: float) -> float:
        """Autothrottle on true airspeed: a rate-limited reference, acceleration damping,
        conditional integration."""
        g = self.gains
        step = g.max_speed_ref_rate_mps2 * dt
        self._speed_ref += _clamp(t.tas_mps - self._speed_ref, -step, step)
        v_err = self._speed_ref - s.tas_mps
        damping = -g.k_accel_per_mps2 * self._accel_mps2
        raw = self.throttle_trim + g.k_speed_per_mps * v_err + self._i_speed + damping
        # conditional integration (anti-windup): no winding further while the throttle sits at
        # a stop in the error's direction. After a failure at a speed well above the target
        # the integrator wound to its -0.6 clamp at idle, the throttle came back 45 s late and
        # the speed undershot the target by 10 kt
        if not ((raw >= 1.0 and v_err > 0) or (raw <= 0.0 and v_err < 0)):
            self._i_speed = _clamp(self._i_speed + g.ki_speed_per_m * v_err * dt, -0.6, 0.6)
        return _clamp(self.throttle_trim + g.k_speed_per_mps * v_err + self._i_speed + damping,
                      0.0, 1.0)

    def _aileron(self, s: Sensors, t: Targets, dt: float) -> float:
        """Bank: a commanded turn, the OEI bank held (bank mode), or heading hold."""
        g = self.gains
        oei_bias = s.live_side_sign * t.oei_bank_rad
        heading_err = wrap_pi(t.heading_rad - s.heading_rad)
        if t.bank_rad is not None:                       # commanded turn
            # the heading integrator is frozen in a turn: it holds the straight-flight bank
            bank_cmd = _clamp(t.bank_rad, -g.max_bank_rad, g.max_bank_rad)
        elif t.lateral_mode == "bank" and s.live_side_sign != 0:
            bank_cmd = oei_bias                          # wings held; rudder holds heading
        else:
            self._i_heading = _clamp(self._i_heading + g.ki_heading_per_s * heading_err * dt,
                                     -g.max_heading_int_rad, g.max_heading_int_rad)
            bank_cmd = _clamp(oei_bias + g.k_heading * heading_err + self._i_heading,
                              -g.max_bank_rad, g.max_bank_rad)
        self.bank_command_rad = bank_cmd
        bank_err = bank_cmd - s.roll_rad
        self._i_bank = _clamp(self._i_bank + g.ki_bank_per_s * bank_err * dt, -g.max_bank_int,
                              g.max_bank_int)
        return g.k_bank * bank_err - g.k_p * s.roll_rate_radps + self._i_bank

    def _rudder(self, s: Sensors, t: Targets, dt: float) -> float:
        """Heading hold (OEI bank mode) or zero sideslip; positive = trailing edge left."""
        g = self.gains
        if t.lateral_mode == "bank" and s.live_side_sign != 0 and t.bank_rad is None:
            heading_err = wrap_pi(t.heading_rad - s.heading_rad)
            self._i_rudder = _clamp(self._i_rudder - g.ki_rudder_heading_per_s * heading_err *
                                    dt, -g.max_rudder_int, g.max_rudder_int)
            return -g.k_rudder_heading * heading_err + self._i_rudder + \
                g.k_yaw_damper * s.yaw_rate_radps
        self._i_rudder = _clamp(self._i_rudder - g.ki_beta_per_s * s.sideslip_rad * dt,
                                -g.max_rudder_int, g.max_rudder_int)
        return -g.k_beta * s.sideslip_rad + self._i_rudder
