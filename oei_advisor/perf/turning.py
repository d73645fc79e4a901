"""Turning flight: sustained level turns (Eq. 39-49), the banked OEI lateral equilibrium and
Vmca per side (§6.5) and the coordinated-turn controls (Eq. 50-53): the margins of a turn to
each side. Which side to prefer is a decision, made in ``oei_advisor.advisor.turn_advice``."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from oei_advisor.perf.atmosphere import G0_MPS2, isa
from oei_advisor.perf.envelope import vmca_lateral_tas_mps
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.trim import thrust_yawing_moment_nm

MAX_BANK_SEARCH_RAD = np.radians(60.0)


class TurnSide(enum.Enum):
    LEFT = 0
    RIGHT = 1
    EITHER = 2
    NONE = 3


@dataclass(frozen=True)
class SustainedTurn:
    mach: np.ndarray
    load_factor: np.ndarray
    bank_rad: np.ndarray
    radius_m: np.ndarray
    rate_radps: np.ndarray
    cl_turn: np.ndarray
    limit: np.ndarray            # "cl_max", "load_factor" or "thrust" per point


def sustained_turn(model: PerformanceModel, mach: ArrayLike, altitude_m: float, mass_kg: float,
                   engine_out: EngineOut = EngineOut.NONE) -> SustainedTurn:
    """Level coordinated turn at the thrust, lift and structural limits.

    Eq. 39: n = sqrt( q/(K W/S) · (T/W - q CD0/(W/S)) ), extended by the OEI windmilling and
    control drag (held at their 1 g values) and the wave drag; limited by CLmax (Eq. 41 and the
    CLT conditions) and by n_max = 3.5 (§6.4.2). Eq. 40: φ = acos(1/n); Eq. 45: r = V²/(g tan φ);
    Eq. 49: ω = g sqrt(n² - 1)/V.
    """
    atm = isa(altitude_m)
    a = model.aircraft.aero
    lf = model.level_flight(mach, altitude_m, mass_kg, engine_out, atm=atm)
    q, w, s = lf.dynamic_pressure_pa, lf.weight_n, model.wing_area_m2
    thrust = lf.operative_engines * lf.thrust_available_per_engine_n
    extra = lf.drag_n - q * s * (a.cd0_clean + a.k_induced_clean * lf.cl**2)
    induced_1g = a.k_induced_clean * w**2 / (q * s)
    n_thrust = np.sqrt(np.maximum(thrust - q * s * a.cd0_clean - extra, 0.0) / induced_1g)
    n_cl = a.cl_max_clean / lf.cl
    n = np.minimum(np.minimum(n_thrust, n_cl), a.max_load_factor)
    limit = np.where(n == n_thrust, "thrust", np.where(n == n_cl, "cl_max", "load_factor"))
    n_level = np.maximum(n, 1.0)
    bank = np.arccos(1.0 / n_level)
    v = lf.tas_mps
    with np.errstate(divide="ignore"):
        radius = np.where(bank > 0, v**2 / (G0_MPS2 * np.tan(bank)), np.inf)
    rate = G0_MPS2 * np.sqrt(n_level**2 - 1.0) / v
    return SustainedTurn(lf.mach, n, bank, radius, rate, lf.cl * n, limit)


def minimum_turn_radius(model: PerformanceModel, altitude_m: float, mass_kg: float,
                        thrust_n: float) -> tuple[float, float, float]:
    """Eq. 46-48 (thrust-limited): R_min, n at R_min and V at R_min for total thrust T."""
    a = model.aircraft.aero
    rho = float(isa(altitude_m).density_kgpm3)
    w = mass_kg * G0_MPS2
    ws = w / model.wing_area_m2
    tw = thrust_n / w
    k, cd0 = a.k_induced_clean, a.cd0_clean
    n_r = np.sqrt(max(2.0 - 4.0 * k * cd0 / tw**2, 1.0))                       # Eq. 47
    v_r = np.sqrt(4.0 * k * ws / (rho * tw))                                  # Eq. 48
    r_min = 4.0 * k * ws / (rho * G0_MPS2 * tw * np.sqrt(max(1 - 4 * k * cd0 / tw**2, 1e-9)))
    return float(r_min), float(n_r), float(v_r)                               # Eq. 46


@dataclass(frozen=True)
class TurnControls:
    """Eq. 51 solution: the controls of a steady level coordinated turn at bank φ."""

    bank_rad: np.ndarray
    angle_of_attack_rad: np.ndarray
    sideslip_rad: np.ndarray
    aileron_rad: np.ndarray
    elevator_rad: np.ndarray
    rudder_rad: np.ndarray
    yawing_moment_nm: np.ndarray     # thrust + windmilling moment balanced by the controls


def coordinated_turn_controls(model: PerformanceModel, mach: float, altitude_m: float,
                              mass_kg: float, engine_out: EngineOut,
                              bank_rad: ArrayLike) -> TurnControls:
    """Eq. 51: five equations (lift, side force, roll, pitch, yaw) in α, β, δa, δe, δr, with
    the turn's rate terms (q̂ = Rgx sinφ tanφ, r̂ = Rgy sinφ; θ ≈ 0 so p̂ ≈ 0). At φ = 0 this is
    Eq. 52, the straight-flight trim with zero bank. The rate derivatives are estimates (see the
    aircraft YAML)."""
    a = model.aircraft.aero
    atm = isa(altitude_m)
    phi = np.atleast_1d(np.asarray(bank_rad, dtype=float))
    lf = model.level_flight(mach, altitude_m, mass_kg, engine_out, atm=atm)
    q = float(lf.dynamic_pressure_pa)
    v = float(lf.tas_mps)
    s, b = model.wing_area_m2, model.span_m
    c_bar = model.aircraft.geometry.wing.mean_aerodynamic_chord_m
    cw = float(lf.weight_n) / (q * s)
    n = 1.0 / np.cos(phi)
    cl_turn = cw * n
    r_gx = G0_MPS2 * c_bar / (2 * v**2)
    r_gy = G0_MPS2 * b / (2 * v**2)
    q_hat = r_gx * np.sin(phi) * np.tan(phi)
    r_hat = r_gy * np.sin(phi)
    # live-engine thrust = turn drag (the 1 g drag plus the extra induced drag of n > 1)
    drag = float(lf.drag_n) + a.k_induced_clean * q * s * (cl_turn**2 - cw**2)
    wm = q * s * model.aero.windmilling_drag_coefficient(mach) if engine_out is not \
        EngineOut.NONE else 0.0
    live = drag / max(lf.operative_engines, 1)
    yaw = thrust_yawing_moment_nm(live, wm, model.engine_arm_m, engine_out.dead_side_sign)
    cn_t = yaw / (q * s * b)
    clr = a.cl_r_per_rad_at_cl0 + a.cl_r_per_rad_per_cl * cl_turn
    matrix = np.array([
        [a.cl_alpha_per_rad, 0.0, 0.0, a.cl_delta_e_per_rad, 0.0],
        [0.0, a.cy_beta_per_rad, a.cy_delta_a_per_rad, 0.0, a.cy_delta_r_per_rad],
        [0.0, a.cl_beta_per_rad, a.cl_delta_a_per_rad, 0.0, a.cl_delta_r_per_rad],
        [a.cm_alpha_per_rad, 0.0, 0.0, a.cm_delta_e_per_rad, 0.0],
        [0.0, a.cn_beta_per_rad, a.cn_delta_a_per_rad, 0.0, a.cn_delta_r_per_rad],
    ])
    rhs = np.stack([
        cl_turn - a.cl0 - a.cl_q_per_rad * q_hat,
        -a.cy_r_per_rad * r_hat + 0.0 * phi,
        -clr * r_hat,
        -a.cm0 - a.cm_q_per_rad * q_hat,
        -cn_t - a.cn_r_per_rad * r_hat,
    ], axis=-1)
    x = np.linalg.solve(matrix, rhs[..., None])[..., 0]
    return TurnControls(phi, x[:, 0], x[:, 1], x[:, 2], x[:, 3], x[:, 4],
                        np.broadcast_to(yaw, phi.shape))


@dataclass(frozen=True)
class SideMargins:
    """What a turn to one side needs and leaves, at the configured bank."""

    side: TurnSide
    bank_rad: float                  # signed (+ right)
    yawing_moment_to_balance_nm: float   # rudder's share, banked straight-flight equilibrium
    rudder_rad: float                # coordinated turn at that bank (Eq. 51)
    aileron_rad: float
    min_control_tas_mps: float       # Vmca at that bank (§6.5.3)
    max_bank_rad: float              # largest |bank| the controls allow at the present speed
    rudder_margin_rad: float


@dataclass(frozen=True)
class TurnMargins:
    """Both sides' margins at one speed and bank: the physics the turn advice is read from."""

    engine_out: EngineOut
    tas_mps: float
    bank_rad: float                  # magnitude
    left: SideMargins
    right: SideMargins


def _banked_yaw_to_balance(model: PerformanceModel, mach: float, altitude_m: float,
                           mass_kg: float, engine_out: EngineOut, bank_rad: float) -> float:
    """§6.5.1-6.5.2: the yawing moment the rudder must supply in banked straight flight
    (bank held, sideslip free, Eq. 20), = -Cnδr δr q S b."""
    lf = model.level_flight(mach, altitude_m, mass_kg, engine_out, bank_rad=bank_rad)
    qsb = float(lf.dynamic_pressure_pa) * model.wing_area_m2 * model.span_m
    return float(-model.aircraft.aero.cn_delta_r_per_rad * lf.rudder_rad * qsb)


def _side(model: PerformanceModel, mach: float, altitude_m: float, mass_kg: float,
          engine_out: EngineOut, side: TurnSide, bank_mag: float) -> SideMargins:
    lim = model.aircraft.limits
    sign = -1.0 if side is TurnSide.LEFT else 1.0
    bank = sign * bank_mag
    ctrl = coordinated_turn_controls(model, mach, altitude_m, mass_kg, engine_out, bank)
    grid = sign * np.linspace(0.0, MAX_BANK_SEARCH_RAD, 61)
    sweep = coordinated_turn_controls(model, mach, altitude_m, mass_kg, engine_out, grid)
    ok = (np.abs(sweep.rudder_rad) <= lim.rudder_rad) & \
        (np.abs(sweep.aileron_rad) <= lim.aileron_rad) & \
        (np.abs(sweep.elevator_rad) <= lim.elevator_rad)
    max_bank = float(np.abs(grid[ok]).max()) if ok[0] else 0.0
    if engine_out is EngineOut.NONE:
        vmca = float("nan")
        yaw = 0.0
    else:
        vmca = vmca_lateral_tas_mps(model, altitude_m, mass_kg, engine_out, bank_rad=bank)
        yaw = _banked_yaw_to_balance(model, mach, altitude_m, mass_kg, engine_out, bank)
    rudder = float(ctrl.rudder_rad[0])
    return SideMargins(side, bank, yaw, rudder, float(ctrl.aileron_rad[0]), vmca, max_bank,
                       lim.rudder_rad - abs(rudder))


def turn_margins(model: PerformanceModel, mach: float, altitude_m: float, mass_kg: float,
                 engine_out: EngineOut, bank_rad: float = np.radians(20.0)) -> TurnMargins:
    """Both sides' margins at ``bank_rad`` (§6.5): the yawing moment to balance, the
    coordinated-turn controls (Eq. 51), Vmca at that bank and the largest bank allowed."""
    bank_mag = abs(bank_rad)
    left = _side(model, mach, altitude_m, mass_kg, engine_out, TurnSide.LEFT, bank_mag)
    right = _side(model, mach, altitude_m, mass_kg, engine_out, TurnSide.RIGHT, bank_mag)
    v = mach * float(isa(altitude_m).speed_of_sound_mps)
    return TurnMargins(engine_out, v, bank_mag, left, right)
