"""Trim: longitudinal (Eq. 19) and lateral-directional with one engine out (Eq. 20-25).

Sign conventions (thesis Fig. 20, stability axes): β positive with the wind from the right;
φ positive right wing down; rudder δr positive trailing edge left (nose-left moment, Cnδr < 0);
aileron δa positive for a right-wing-down rolling moment (Clδa > 0); elevator δe positive
trailing edge down. N positive nose right. A right engine out leaves the left engine's thrust
and the right engine's windmilling drag both yawing the nose right: N_T > 0.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from oei_advisor.aircraft.loader import Aerodynamics as AeroData


@dataclass(frozen=True)
class LongitudinalTrim:
    angle_of_attack_rad: np.ndarray
    elevator_rad: np.ndarray


@dataclass(frozen=True)
class LateralTrim:
    sideslip_rad: np.ndarray
    aileron_rad: np.ndarray
    rudder_rad: np.ndarray
    bank_rad: np.ndarray
    side_force_coefficient: np.ndarray   # aerodynamic side force on wing area (fin load)


def longitudinal_trim(a: AeroData, cl_required: ArrayLike, ih_rad: float = 0.0) -> LongitudinalTrim:
    """Eq. 19: [CLα CLδe; Cmα Cmδe][α; δe] = [CL - CL0 - CLih ih; -Cm0 - Cmih ih]."""
    cl = np.asarray(cl_required, dtype=float)
    r1 = cl - a.cl0 - a.cl_ih_per_rad * ih_rad
    r2 = -a.cm0 - a.cm_ih_per_rad * ih_rad
    det = a.cl_alpha_per_rad * a.cm_delta_e_per_rad - a.cl_delta_e_per_rad * a.cm_alpha_per_rad
    alpha = (r1 * a.cm_delta_e_per_rad - a.cl_delta_e_per_rad * r2) / det
    elevator = (a.cl_alpha_per_rad * r2 - a.cm_alpha_per_rad * r1) / det
    return LongitudinalTrim(alpha, elevator)


def thrust_yawing_moment_nm(
    live_thrust_n: ArrayLike, windmill_drag_n: ArrayLike, arm_m: float, dead_side_sign: ArrayLike
) -> np.ndarray:
    """Eq. 22: N_Twme = (T_live + D_wme)·l_e, signed: ``dead_side_sign`` = +1 right engine out
    (nose-right moment), -1 left engine out, 0 all engines operating."""
    return np.asarray(dead_side_sign) * (np.asarray(live_thrust_n) + windmill_drag_n) * arm_m


def max_sideslip_rad(a: AeroData, yaw_moment_coefficient: ArrayLike) -> np.ndarray:
    """Eq. 23: weathercock sideslip with free controls, β_max = -C_N,T / Cnβ."""
    return -np.asarray(yaw_moment_coefficient) / a.cn_beta_per_rad


def rudder_for_sideslip_rad(
    a: AeroData, yaw_moment_coefficient: ArrayLike, sideslip_rad: ArrayLike = 0.0
) -> np.ndarray:
    """Eq. 24: rudder for a desired sideslip with no aileron, δr = -(Cnβ β + C_N,T)/Cnδr."""
    return -(a.cn_beta_per_rad * np.asarray(sideslip_rad) + yaw_moment_coefficient) / \
        a.cn_delta_r_per_rad


def aileron_for_zero_roll_rad(
    a: AeroData, sideslip_rad: ArrayLike, rudder_rad: ArrayLike = 0.0,
    roll_moment_coefficient: ArrayLike = 0.0,
) -> np.ndarray:
    """Eq. 25: aileron for zero rolling moment, δa = -(Clβ β + Clδr δr + C_L,T)/Clδa."""
    return -(
        a.cl_beta_per_rad * np.asarray(sideslip_rad)
        + a.cl_delta_r_per_rad * np.asarray(rudder_rad)
        + roll_moment_coefficient
    ) / a.cl_delta_a_per_rad


def lateral_matrix(a: AeroData) -> np.ndarray:
    """The Eq. 20 matrix [[Cyβ Cyδa Cyδr], [Clβ Clδa Clδr], [Cnβ Cnδa Cnδr]] (per rad)."""
    return np.array([
        [a.cy_beta_per_rad, a.cy_delta_a_per_rad, a.cy_delta_r_per_rad],
        [a.cl_beta_per_rad, a.cl_delta_a_per_rad, a.cl_delta_r_per_rad],
        [a.cn_beta_per_rad, a.cn_delta_a_per_rad, a.cn_delta_r_per_rad],
    ])


@functools.lru_cache(maxsize=32)
def _inverse(a: AeroData, mode: str) -> np.ndarray:
    """Inverse of the Eq. 20 matrix (bank given) or of its roll/yaw block (β given)."""
    if mode == "bank":
        return np.linalg.inv(lateral_matrix(a))
    return np.linalg.inv(np.array([[a.cl_delta_a_per_rad, a.cl_delta_r_per_rad],
                                   [a.cn_delta_a_per_rad, a.cn_delta_r_per_rad]]))


def lateral_trim(
    a: AeroData,
    weight_over_qs: ArrayLike,
    yaw_moment_coefficient: ArrayLike,
    *,
    bank_rad: ArrayLike | None = None,
    sideslip_rad: ArrayLike | None = None,
    roll_moment_coefficient: ArrayLike = 0.0,
) -> LateralTrim:
    """Eq. 20, steady straight flight, thrust side force and thrust rolling moment neglected.

    Give ``bank_rad`` (solve β, δa, δr) or ``sideslip_rad`` (solve φ, δa, δr); W/(qS) is the
    weight over dynamic pressure times wing area, C_N,T = N_Twme/(q S b) the thrust moment.
    """
    if (bank_rad is None) == (sideslip_rad is None):
        raise ValueError("give exactly one of bank_rad or sideslip_rad")
    w = np.asarray(weight_over_qs, dtype=float)
    cn_t = np.asarray(yaw_moment_coefficient, dtype=float)
    cl_t = np.asarray(roll_moment_coefficient, dtype=float)
    if bank_rad is not None:
        phi = np.asarray(bank_rad, dtype=float)
        rhs = np.stack(np.broadcast_arrays(-w * np.sin(phi), -cl_t, -cn_t), axis=-1)
        x = rhs @ _inverse(a, "bank").T
        beta, da, dr = x[..., 0], x[..., 1], x[..., 2]
        phi = np.broadcast_to(phi, beta.shape)
    else:
        beta = np.asarray(sideslip_rad, dtype=float)
        # roll and yaw rows give δa, δr; the side-force row then gives sin φ
        rhs = np.stack(np.broadcast_arrays(-cl_t - a.cl_beta_per_rad * beta,
                                           -cn_t - a.cn_beta_per_rad * beta), axis=-1)
        x = rhs @ _inverse(a, "zero_sideslip").T
        da, dr = x[..., 0], x[..., 1]
        side = a.cy_beta_per_rad * beta + a.cy_delta_a_per_rad * da + a.cy_delta_r_per_rad * dr
        phi = np.arcsin(np.clip(-side / np.maximum(w, 1e-9), -1.0, 1.0))
        beta = np.broadcast_to(beta, da.shape)
    side_force = a.cy_beta_per_rad * beta + a.cy_delta_a_per_rad * da + a.cy_delta_r_per_rad * dr
    return LateralTrim(beta, da, dr, phi, side_force)
