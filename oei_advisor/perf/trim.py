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


@dataclass(frozen=True)
class AffineLateralTrim:
    """The Eq. 20 solution as affine functions of the thrust yawing-moment coefficient C_N,T:
    each of β, δa, δr and the side force CY is ``per_w·W/(qS) + const + slope·C_N,T``, with
    per_w, const and slope per row (small arrays: the mode and the bank), so that a whole grid
    costs a few array operations. With the bank given the solution is affine; with the sideslip
    given, φ = asin(-CY/(W/qS)) follows from CY."""

    per_w: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]     # β, δa, δr, CY
    const: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None
    slope: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    weight_over_qs: np.ndarray
    bank_rad: np.ndarray | None          # given bank; None when the sideslip was given
    bank_solved: np.ndarray | None = None    # mixed rows: True where β = 0 and φ is solved

    def at(self, yaw_moment_coefficient: ArrayLike) -> LateralTrim:
        """The trim for this C_N,T."""
        u = np.asarray(yaw_moment_coefficient, dtype=float)
        w = self.weight_over_qs
        values = [p * w + k * u for p, k in zip(self.per_w, self.slope, strict=True)]
        if self.const is not None:
            values = [v + c for v, c in zip(values, self.const, strict=True)]
        beta, da, dr, side = values
        if self.bank_rad is None or self.bank_solved is not None:
            solved = np.arcsin(np.minimum(np.maximum(-side / np.maximum(w, 1e-9), -1.0), 1.0))
            phi = solved if self.bank_rad is None else \
                np.where(self.bank_solved, solved, self.bank_rad)
        else:
            phi = np.broadcast_to(self.bank_rad, np.shape(side))
        return LateralTrim(beta, da, dr, phi, side)


def _bank_held(a: AeroData, phi: np.ndarray) -> tuple[tuple, tuple]:
    """Eq. 20 with the bank given: (β, δa, δr, CY) = per_w·W/qS + slope·C_N,T, where
    per_w = inv[:, 0]·(-sin φ) and CY = -W/qS sin φ whatever C_N,T."""
    inv = _inverse(a, "bank")
    g = -np.sin(phi)
    return (*(inv[i, 0] * g for i in range(3)), g), (*(-inv[i, 2] for i in range(3)), 0.0)


def _sideslip_held_slope(a: AeroData) -> tuple:
    """Eq. 20 at zero sideslip: (β, δa, δr, CY) per unit C_N,T (φ solved from the side
    force): β = 0, (δa, δr) = -inv[:, 1], CY = (Cyδa, Cyδr)·(δa, δr)."""
    inv = _inverse(a, "zero_sideslip")
    da1, dr1 = -inv[0, 1], -inv[1, 1]
    return 0.0, da1, dr1, a.cy_delta_a_per_rad * da1 + a.cy_delta_r_per_rad * dr1


def lateral_trim_affine(
    a: AeroData,
    weight_over_qs: ArrayLike,
    *,
    bank_rad: ArrayLike | None = None,
    sideslip_rad: ArrayLike | None = None,
    roll_moment_coefficient: ArrayLike = 0.0,
) -> AffineLateralTrim:
    """Eq. 20 solved once per condition for any C_N,T (a batched linear solve: the matrix is
    the aircraft's, the right-hand side is affine in C_N,T)."""
    if (bank_rad is None) == (sideslip_rad is None):
        raise ValueError("give exactly one of bank_rad or sideslip_rad")
    w = np.asarray(weight_over_qs, dtype=float)
    cl_t = np.asarray(roll_moment_coefficient, dtype=float)
    cy = (a.cy_beta_per_rad, a.cy_delta_a_per_rad, a.cy_delta_r_per_rad)
    const = None
    if bank_rad is not None:
        phi = np.asarray(bank_rad, dtype=float)
        inv = _inverse(a, "bank")
        per_w, slope = _bank_held(a, phi)
        if np.any(cl_t):
            const = (*(-inv[i, 1] * cl_t for i in range(3)), 0.0 * cl_t)
    else:
        beta = np.asarray(sideslip_rad, dtype=float)
        phi = None
        inv = _inverse(a, "zero_sideslip")
        r0, r1 = -cl_t - a.cl_beta_per_rad * beta, -a.cn_beta_per_rad * beta
        per_w = (0.0, 0.0, 0.0, 0.0)
        slope = _sideslip_held_slope(a)
        if np.any(beta) or np.any(cl_t):
            da0 = inv[0, 0] * r0 + inv[0, 1] * r1
            dr0 = inv[1, 0] * r0 + inv[1, 1] * r1
            const = (beta, da0, dr0, cy[0] * beta + cy[1] * da0 + cy[2] * dr0)
    arr = np.asarray
    return AffineLateralTrim(tuple(map(arr, per_w)), None if const is None else
                             tuple(map(arr, const)), tuple(map(arr, slope)), w, phi)


def lateral_trim_affine_rows(a: AeroData, weight_over_qs: np.ndarray,
                             bank_rad: np.ndarray) -> AffineLateralTrim:
    """Eq. 20 for rows of different lateral modes at once: a finite ``bank_rad`` holds that
    bank (β solved), a NaN holds zero sideslip (φ solved). ``bank_rad`` is small (one value per
    row), so the mode costs nothing per point."""
    w = np.asarray(weight_over_qs, dtype=float)
    bank = np.asarray(bank_rad, dtype=float)
    zs = np.isnan(bank)
    phi = np.where(zs, 0.0, bank)
    bank_per_w, bank_slope = _bank_held(a, phi)
    zs_slope = _sideslip_held_slope(a)
    per_w = tuple(np.where(zs, 0.0, x) for x in bank_per_w)
    slope = tuple(np.where(zs, z, b) for z, b in zip(zs_slope, bank_slope, strict=True))
    return AffineLateralTrim(per_w, None, slope, w, phi, zs if zs.any() else None)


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
    affine = lateral_trim_affine(a, weight_over_qs, bank_rad=bank_rad, sideslip_rad=sideslip_rad,
                                 roll_moment_coefficient=roll_moment_coefficient)
    trim = affine.at(yaw_moment_coefficient)
    shape = np.broadcast(trim.sideslip_rad, trim.aileron_rad, trim.rudder_rad,
                         trim.side_force_coefficient).shape
    return LateralTrim(*(np.broadcast_to(x, shape) for x in (
        trim.sideslip_rad, trim.aileron_rad, trim.rudder_rad, trim.bank_rad,
        trim.side_force_coefficient)))
