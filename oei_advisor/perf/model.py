"""Steady level flight of the aircraft, AEO or OEI: forces, trim and fuel flow.

Binds the aircraft data and a model variant; every other physics module is called from here,
and the envelope, cruise and turning modules build on :meth:`PerformanceModel.level_flight`.
All inputs broadcast (numpy), so a whole speed sweep is one call.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from oei_advisor.aircraft.loader import Aircraft, Variant, load_aircraft
from oei_advisor.perf.aero import Aerodynamics
from oei_advisor.perf.atmosphere import G0_MPS2, Atmosphere, dynamic_pressure_pa, isa
from oei_advisor.perf.propulsion import Propulsion
from oei_advisor.perf.trim import (
    AffineLateralTrim,
    lateral_trim_affine,
    lateral_trim_affine_rows,
    longitudinal_trim,
)

DEFAULT_VARIANT = "corrected"


class EngineOut(enum.Enum):
    NONE = "none"
    LEFT = "left"
    RIGHT = "right"

    @property
    def dead_side_sign(self) -> int:
        """+1 right engine out, -1 left engine out, 0 all engines operating."""
        return {EngineOut.NONE: 0, EngineOut.LEFT: -1, EngineOut.RIGHT: 1}[self]

    @property
    def live_side_sign(self) -> int:
        """Sign of a bank toward the live engine (+1 = right wing down)."""
        return -self.dead_side_sign


@dataclass(frozen=True)
class LevelFlight:
    """Everything about steady, straight, level flight at the given condition (arrays)."""

    mach: np.ndarray
    tas_mps: np.ndarray
    dynamic_pressure_pa: np.ndarray
    weight_n: np.ndarray
    cl: np.ndarray
    cd_clean: np.ndarray
    drag_clean_n: np.ndarray
    drag_windmill_n: np.ndarray
    drag_controls_n: np.ndarray
    drag_n: np.ndarray
    thrust_required_per_engine_n: np.ndarray
    thrust_available_per_engine_n: np.ndarray
    operative_engines: int
    sfc_per_s: np.ndarray
    fuel_flow_kgps: np.ndarray
    angle_of_attack_rad: np.ndarray
    elevator_rad: np.ndarray
    sideslip_rad: np.ndarray
    aileron_rad: np.ndarray
    rudder_rad: np.ndarray
    bank_rad: np.ndarray
    yawing_moment_nm: np.ndarray

    @property
    def excess_thrust_n(self) -> np.ndarray:
        return self.operative_engines * self.thrust_available_per_engine_n - self.drag_n

    @property
    def trim_drag_fraction(self) -> np.ndarray:
        """(total - clean)/clean: windmilling plus control-surface drag (Eq. 27)."""
        return (self.drag_n - self.drag_clean_n) / self.drag_clean_n

    @property
    def specific_range_mpkg(self) -> np.ndarray:
        """Eq. 33 per unit fuel mass: V / fuel flow."""
        return self.tas_mps / self.fuel_flow_kgps


@dataclass(frozen=True)
class _Lateral:
    """The one-engine-out lateral state: windmilling and control drag, and the trim."""

    drag_windmill_n: np.ndarray
    drag_controls_n: np.ndarray
    sideslip_rad: np.ndarray
    aileron_rad: np.ndarray
    rudder_rad: np.ndarray
    bank_rad: np.ndarray
    yawing_moment_nm: np.ndarray


class Forces(NamedTuple):
    """The force balance of :meth:`PerformanceModel.forces` (arrays, broadcast shapes)."""

    mach: np.ndarray
    dynamic_pressure_pa: np.ndarray
    weight_n: np.ndarray
    cl: np.ndarray
    cd_clean: np.ndarray
    drag_clean_n: np.ndarray
    lateral: _Lateral
    drag_n: np.ndarray


def _full(x: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """``x`` broadcast to ``shape`` (itself when it has that shape already: broadcast_to costs
    microseconds, and the solve calls this dozens of times)."""
    return x if np.shape(x) == shape else np.broadcast_to(x, shape)


class PerformanceModel:
    """The thesis's performance model for one aircraft and one variant."""

    def __init__(self, aircraft: Aircraft | None = None, variant: str = DEFAULT_VARIANT) -> None:
        aircraft = aircraft or load_aircraft()
        self.variant: Variant = aircraft.variant(variant)
        # the variant's own coefficients where it has them (corrected: geometric lateral
        # control derivatives), so every reader of model.aircraft.aero sees the same data
        self.aircraft = replace(aircraft, aero=aircraft.aero_for(self.variant)) \
            if self.variant.aero_overrides else aircraft
        self.propulsion = Propulsion(self.aircraft.propulsion, self.variant)
        self.aero = Aerodynamics(self.aircraft, self.variant)
        self.engine_arm_m = self.aircraft.engine_arm_m(self.variant)
        self._control_weights = self.aero.control_drag_weights()
        self._lateral_templates: dict[tuple, AffineLateralTrim] = {}
        self._quadratic_templates: dict[int, tuple] = {}
        # figures solved once per model and kept (oei_advisor.perf.solution: the altitude
        # capability, the windmilling drag on the fixed grids)
        self.caches: dict[str, dict] = {}

    @property
    def name(self) -> str:
        return self.variant.name

    @property
    def wing_area_m2(self) -> float:
        return self.aircraft.geometry.wing.area_m2

    @property
    def span_m(self) -> float:
        return self.aircraft.geometry.wing.span_m

    def stall_tas_mps(self, density_kgpm3: ArrayLike, mass_kg: ArrayLike,
                      load_factor: ArrayLike = 1.0) -> np.ndarray:
        """Eq. 14: Vs = sqrt(2 n W / (ρ S CLmax)), clean CLmax (broadcasts; floats in, a
        float out)."""
        if type(density_kgpm3) is float and type(mass_kg) is float and \
                type(load_factor) in (float, int):
            # the per-input path (two calls per sample): math, not numpy's array machinery
            # the same operations in the same order as the array path: the same float
            n_w = 2.0 * G0_MPS2 * (mass_kg * load_factor)
            rho_s_cl = density_kgpm3 * (self.wing_area_m2 * self.aircraft.aero.cl_max_clean)
            if rho_s_cl == 0:          # as numpy: ±inf, or NaN for 0/0
                q = math.nan if n_w == 0 or math.isnan(n_w) else \
                    math.copysign(math.inf, n_w) * math.copysign(1.0, rho_s_cl)
            else:
                q = n_w / rho_s_cl
            return math.sqrt(q) if q >= 0 else math.nan
        return np.sqrt(2.0 * G0_MPS2 * np.multiply(mass_kg, load_factor) / (
            np.multiply(density_kgpm3, self.wing_area_m2 * self.aircraft.aero.cl_max_clean)))

    def operative_engines(self, engine_out: EngineOut) -> int:
        n = self.aircraft.propulsion.engine_count
        return n if engine_out is EngineOut.NONE else n - 1

    def forces(
        self,
        mach: ArrayLike,
        atm: Atmosphere,
        mass_kg: ArrayLike,
        engine_out: EngineOut = EngineOut.NONE,
        *,
        bank_rad: ArrayLike | None = None,
        load_factor: ArrayLike = 1.0,
        live_thrust_n: ArrayLike | None = None,
        zero_sideslip: bool = False,
        windmill_cd: np.ndarray | None = None,
    ) -> Forces:
        """The force and moment balance of steady level flight, without the fuel flow
        (Eq. 13, 6, 20-22, 27): what the envelope, Vmca and the ceiling need."""
        m = np.asarray(mach, dtype=float)
        q = dynamic_pressure_pa(m, atm.pressure_pa)
        weight = np.asarray(mass_kg, dtype=float) * G0_MPS2
        cl = weight * load_factor / (q * self.wing_area_m2) if np.ndim(load_factor) or \
            load_factor != 1.0 else weight / (q * self.wing_area_m2)            # Eq. 13
        cd_clean = self.aero.clean_drag_coefficient(cl, m)                # Eq. 6 (+ wave)
        drag_clean = q * self.wing_area_m2 * cd_clean
        if engine_out is EngineOut.NONE:
            extra = [np.asarray(x) for x in (bank_rad, live_thrust_n) if x is not None]
            zeros = np.zeros(np.broadcast(m, q, cl, *extra).shape)
            phi = _full(np.asarray(0.0 if bank_rad is None else bank_rad, dtype=float),
                        zeros.shape)
            lat = _Lateral(zeros, zeros, zeros, zeros, zeros, phi, zeros)
            drag = drag_clean if drag_clean.shape == zeros.shape else drag_clean + zeros
        else:
            lat = self._oei_lateral(m, q, weight, drag_clean, engine_out, bank_rad,
                                    live_thrust_n, zero_sideslip, windmill_cd)
            drag = drag_clean + lat.drag_windmill_n + lat.drag_controls_n
        return Forces(m, q, weight, cl, cd_clean, drag_clean, lat, drag)

    def control_demand(self, mach: np.ndarray, atm: Atmosphere, mass_kg: float,
                       engine_out: EngineOut, bank_rad: np.ndarray, live_thrust_n: np.ndarray,
                       windmill_cd: np.ndarray | None = None
                       ) -> tuple[np.ndarray, np.ndarray]:
        """Rudder and aileron (rad) of the Eq. 20 trim with the live engine's thrust given
        (Eq. 22), rows of ``bank_rad`` (NaN: zero sideslip) against the Mach grid: what Vmca is
        read from. The same trim as :meth:`forces` with ``live_thrust_n``, without the drag."""
        m = np.asarray(mach, dtype=float)
        qs = dynamic_pressure_pa(m, atm.pressure_pa) * self.wing_area_m2
        w = (mass_kg * G0_MPS2) / qs
        affine = self._lateral_affine(w, engine_out, np.asarray(bank_rad), False)
        k = engine_out.dead_side_sign * self.engine_arm_m / self.span_m
        if windmill_cd is None:
            windmill_cd = self.aero.windmilling_drag_coefficient(m)
        u = k * (live_thrust_n / qs + windmill_cd)
        (_, pa, pr, _), (_, sa, sr, _) = affine.per_w, affine.slope
        rudder, aileron = pr * w + sr * u, pa * w + sa * u
        if affine.const is not None:
            rudder, aileron = rudder + affine.const[2], aileron + affine.const[1]
        return rudder, aileron

    def level_flight(
        self,
        mach: ArrayLike,
        altitude_m: ArrayLike,
        mass_kg: ArrayLike,
        engine_out: EngineOut = EngineOut.NONE,
        *,
        atm: Atmosphere | None = None,
        bank_rad: ArrayLike | None = None,
        load_factor: ArrayLike = 1.0,
        live_thrust_n: ArrayLike | None = None,
        zero_sideslip: bool = False,
    ) -> LevelFlight:
        """Steady level flight (Eq. 13, 6, 19, 20-22, 27 and 5).

        With one engine out the lateral trim follows the variant: a bank of the configured
        angle toward the live engine (``bank`` mode) or zero sideslip. ``bank_rad`` overrides
        the bank (then β is solved; a NaN in it means zero sideslip for that row);
        ``zero_sideslip`` forces β = 0 (then φ is solved).
        ``load_factor`` > 1 gives the lift of a level turn.
        ``live_thrust_n`` fixes the live engine's thrust for the yawing moment (Vmca studies);
        by default it equals the drag. All inputs broadcast.
        """
        atm = atm if atm is not None else isa(altitude_m)
        f = self.forces(mach, atm, mass_kg, engine_out, bank_rad=bank_rad,
                        load_factor=load_factor, live_thrust_n=live_thrust_n,
                        zero_sideslip=zero_sideslip)
        m, q, drag, lat = f.mach, f.dynamic_pressure_pa, f.drag_n, f.lateral
        lon = longitudinal_trim(self.aircraft.aero, f.cl)                 # Eq. 19
        n_live = self.operative_engines(engine_out)
        sfc, fuel_flow = self.fuel_flow(m, q, atm, drag, n_live)
        available = self.propulsion.available_thrust_n(m, atm, engine_out is not EngineOut.NONE)
        shape = drag.shape
        return LevelFlight(
            mach=_full(m, shape), tas_mps=_full(m * atm.speed_of_sound_mps, shape),
            dynamic_pressure_pa=_full(q, shape), weight_n=_full(f.weight_n, shape),
            cl=_full(f.cl, shape), cd_clean=_full(f.cd_clean, shape),
            drag_clean_n=_full(f.drag_clean_n, shape),
            drag_windmill_n=_full(lat.drag_windmill_n, shape),
            drag_controls_n=_full(lat.drag_controls_n, shape), drag_n=drag,
            thrust_required_per_engine_n=drag / n_live,
            thrust_available_per_engine_n=_full(available, shape),
            operative_engines=n_live, sfc_per_s=_full(sfc, shape),
            fuel_flow_kgps=_full(fuel_flow, shape),
            angle_of_attack_rad=_full(lon.angle_of_attack_rad, shape),
            elevator_rad=_full(lon.elevator_rad, shape),
            sideslip_rad=_full(lat.sideslip_rad, shape),
            aileron_rad=_full(lat.aileron_rad, shape),
            rudder_rad=_full(lat.rudder_rad, shape),
            bank_rad=_full(lat.bank_rad, shape),
            yawing_moment_nm=_full(lat.yawing_moment_nm, shape),
        )

    def _oei_lateral(self, m: np.ndarray, q: np.ndarray, weight: np.ndarray,
                     drag_clean: np.ndarray, engine_out: EngineOut, bank_rad: ArrayLike | None,
                     live_thrust_n: ArrayLike | None, zero_sideslip: bool,
                     windmill_cd: np.ndarray | None = None) -> _Lateral:
        """One engine out: windmilling drag (Eq. 21), the thrust yawing moment (Eq. 22), the
        lateral trim (Eq. 20) and the control drag (Eq. 2, 3, 27), solved together in closed
        form.

        The live engine's thrust must meet a drag that the trim itself adds: T = D_clean + D_wm
        + qS·ΔCD(δ), the deflections are affine in C_N,T = k (T + D_wm), k = ±l_e/(qSb), and
        ΔCD is a quadratic form in them. So C_N,T solves one quadratic per point:
        qS c2 u² + (qS c1 - 1/k) u + (D_clean + D_wm + D_wm,phys + qS c0) = 0, whose root of
        smaller magnitude is the physical trim (it is the limit of the fixed-point iteration
        T_{n+1} = D(T_n), which converges because the trim drag is a few % of the total).
        NaN where no trim exists (the control drag would outgrow any thrust)."""
        s = self.wing_area_m2
        qs = q * s
        if windmill_cd is None:
            windmill_cd = self.aero.windmilling_drag_coefficient(m)
        drag_wm_physical = qs * windmill_cd                                  # Eq. 21
        qsb = qs * self.span_m
        w = weight / qs
        affine = self._lateral_affine(w, engine_out, bank_rad, zero_sideslip)
        inv_k = qsb * (engine_out.dead_side_sign / self.engine_arm_m)   # 1/k, k = C_N,T per N
        if live_thrust_n is not None:
            # the live engine's thrust is given (Vmca): no drag balance to solve
            u = (np.asarray(live_thrust_n, dtype=float) + drag_wm_physical) / inv_k   # Eq. 22
            lat = affine.at(u)
            return _Lateral(drag_wm_physical if self.variant.windmilling_drag else
                            np.zeros_like(q), np.zeros_like(u), lat.sideslip_rad,
                            lat.aileron_rad, lat.rudder_rad, lat.bank_rad, u * qsb)
        # ΔCD = c0 + c1 u + c2 u² (Eq. 2, 3, 27 as a quadratic form in the deflections)
        if affine.const is None:
            # the offsets ∝ W/qS: c0 = A0 w², c1 = A1 w, with A0, A1, c2 kept per mode
            a0, a1, c2 = self._control_quadratic(affine)
            c0, c1 = a0 * (w * w), a1 * w
        else:
            (_, pa, pr, py), (_, ca, cr, cy) = affine.per_w, affine.const
            c0, c1, c2 = self._quadratic_form((pa * w + ca, pr * w + cr, py * w + cy),
                                              affine.slope[1:])
        wm = drag_wm_physical if self.variant.windmilling_drag else np.zeros_like(q)
        qa, qb = qs * c2, qs * c1 - inv_k
        qc = drag_clean + wm + drag_wm_physical + qs * c0
        with np.errstate(invalid="ignore"):
            u = -2.0 * qc / (qb + np.copysign(np.sqrt(qb * qb - 4.0 * qa * qc), qb))
        lat = affine.at(u)
        drag_ctrl = qs * (c0 + (c1 + c2 * u) * u)                               # Eq. 2, 3, 27
        return _Lateral(wm, drag_ctrl, lat.sideslip_rad, lat.aileron_rad, lat.rudder_rad,
                        lat.bank_rad, u * qsb)

    def fuel_flow(self, m: np.ndarray, q: np.ndarray, atm: Atmosphere, drag: np.ndarray,
                   n_live: int, on_grid: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 5: SFC at the variant's thrust basis, and the fuel flow SFC x drag / g.
        ``on_grid``: ``m`` is a fixed Mach grid on the last axis (a faster, equal path)."""
        if self.variant.sfc_thrust_basis == "zero_lift_drag":
            sfc_thrust = q * (self.wing_area_m2 * self.aircraft.aero.cd0_clean / n_live)
        else:
            sfc_thrust = drag * (1.0 / n_live)
        if on_grid:
            sfc = self.propulsion.sfc_on_grid_per_s(m, atm, sfc_thrust)
        else:
            sfc = self.propulsion.sfc_per_s(m, atm, sfc_thrust)
        return sfc, sfc * drag * (1.0 / G0_MPS2)

    def _lateral_affine(self, w_over_qs: np.ndarray, engine_out: EngineOut,
                        bank_rad: ArrayLike | None, zero_sideslip: bool = False
                        ) -> AffineLateralTrim:
        """The Eq. 20 trim for the lateral mode asked for: zero sideslip, a given bank, or the
        variant's policy (bank toward the live engine, or zero sideslip). The coefficients
        depend on the mode and the bank only: they are kept per mode (a solve asks for the same
        few again and again), and only W/qS is the condition's."""
        key = self._lateral_key(engine_out, bank_rad, zero_sideslip)
        template = self._lateral_templates.get(key) if key is not None else None
        if template is None:
            template = self._lateral_affine_uncached(1.0, engine_out, bank_rad, zero_sideslip)
            if key is not None and len(self._lateral_templates) < 256:
                self._lateral_templates[key] = template
        return AffineLateralTrim(template.per_w, template.const, template.slope,
                                 np.asarray(w_over_qs, dtype=float), template.bank_rad,
                                 template.bank_solved)

    @staticmethod
    def _lateral_key(engine_out: EngineOut, bank_rad: ArrayLike | None,
                     zero_sideslip: bool) -> tuple | None:
        if bank_rad is None or zero_sideslip:
            return (engine_out, zero_sideslip, None)
        if np.size(bank_rad) > 8:
            return None
        b = np.asarray(bank_rad, dtype=float)
        return (engine_out, False, b.shape, tuple(None if np.isnan(x) else float(x)
                                                   for x in b.ravel()))

    def _lateral_affine_uncached(self, w_over_qs: ArrayLike, engine_out: EngineOut,
                                 bank_rad: ArrayLike | None, zero_sideslip: bool
                                 ) -> AffineLateralTrim:
        a = self.aircraft.aero
        if zero_sideslip:
            return lateral_trim_affine(a, w_over_qs, sideslip_rad=0.0)
        if bank_rad is not None:
            if np.ndim(bank_rad) and np.isnan(bank_rad).any():
                return lateral_trim_affine_rows(a, w_over_qs, np.asarray(bank_rad))
            return lateral_trim_affine(a, w_over_qs, bank_rad=bank_rad)
        if self.variant.lateral_trim_mode == "bank":
            bank = engine_out.live_side_sign * self.aircraft.limits.bank_toward_live_engine_rad
            return lateral_trim_affine(a, w_over_qs, bank_rad=bank)
        return lateral_trim_affine(a, w_over_qs, sideslip_rad=0.0)

    def _quadratic_form(self, offset: tuple, slope: tuple) -> tuple:
        """(c0, c1, c2) of w_r δr² + w_a δa² + w_y CY² for (δa, δr, CY) = offset + slope·u."""
        w_r, w_a, w_y = self._control_weights
        (oa, orr, oy), (sa, sr, sy) = offset, slope
        return (w_r * orr * orr + w_a * oa * oa + w_y * oy * oy,
                2.0 * (w_r * orr * sr + w_a * oa * sa + w_y * oy * sy),
                w_r * sr * sr + w_a * sa * sa + w_y * sy * sy)

    def _control_quadratic(self, affine: AffineLateralTrim) -> tuple:
        """(A0, A1, c2) of ΔCD = A0 w² + A1 w u + c2 u² for an affine trim without constants,
        kept per coefficient set (they depend on the mode and bank only)."""
        key = id(affine.per_w)
        hit = self._quadratic_templates.get(key)
        if hit is not None and hit[0] is affine.per_w:
            return hit[1]
        value = self._quadratic_form(affine.per_w[1:], affine.slope[1:])
        if len(self._quadratic_templates) < 256:
            self._quadratic_templates[key] = (affine.per_w, value)
        return value
