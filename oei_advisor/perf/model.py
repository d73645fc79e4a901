"""Steady level flight of the aircraft, AEO or OEI: forces, trim and fuel flow.

Binds the aircraft data and a model variant; every other physics module is called from here,
and the envelope, cruise and turning modules build on :meth:`PerformanceModel.level_flight`.
All inputs broadcast (numpy), so a whole speed sweep is one call.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from oei_advisor.aircraft.loader import Aircraft, Variant, load_aircraft
from oei_advisor.perf.aero import Aerodynamics
from oei_advisor.perf.atmosphere import G0_MPS2, Atmosphere, dynamic_pressure_pa, isa
from oei_advisor.perf.propulsion import Propulsion
from oei_advisor.perf.trim import lateral_trim, longitudinal_trim, thrust_yawing_moment_nm

DEFAULT_VARIANT = "corrected"
# fixed-point passes for the OEI drag <-> live-engine thrust <-> rudder/aileron coupling;
# the trim drag is a few % of the total, so the error shrinks by ~30x per pass
OEI_TRIM_PASSES = 4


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


class PerformanceModel:
    """The thesis's performance model for one aircraft and one variant."""

    def __init__(self, aircraft: Aircraft | None = None, variant: str = DEFAULT_VARIANT) -> None:
        self.aircraft = aircraft or load_aircraft()
        self.variant: Variant = self.aircraft.variant(variant)
        self.propulsion = Propulsion(self.aircraft.propulsion, self.variant)
        self.aero = Aerodynamics(self.aircraft, self.variant)
        self.engine_arm_m = self.aircraft.engine_arm_m(self.variant)

    @property
    def name(self) -> str:
        return self.variant.name

    @property
    def wing_area_m2(self) -> float:
        return self.aircraft.geometry.wing.area_m2

    @property
    def span_m(self) -> float:
        return self.aircraft.geometry.wing.span_m

    def operative_engines(self, engine_out: EngineOut) -> int:
        n = self.aircraft.propulsion.engine_count
        return n if engine_out is EngineOut.NONE else n - 1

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
        the bank (then β is solved); ``zero_sideslip`` forces β = 0 (then φ is solved).
        ``load_factor`` > 1 gives the lift of a level turn.
        ``live_thrust_n`` fixes the live engine's thrust for the yawing moment (Vmca studies);
        by default it equals the drag.
        """
        atm = atm if atm is not None else isa(altitude_m)
        m = np.asarray(mach, dtype=float)
        q = dynamic_pressure_pa(m, atm.pressure_pa)
        weight = np.asarray(mass_kg, dtype=float) * G0_MPS2
        cl = weight * np.asarray(load_factor, dtype=float) / (q * self.wing_area_m2)   # Eq. 13
        cd_clean = self.aero.clean_drag_coefficient(cl, m)                # Eq. 6 (+ wave)
        drag_clean = q * self.wing_area_m2 * cd_clean
        lon = longitudinal_trim(self.aircraft.aero, cl)                   # Eq. 19
        zeros = np.zeros(np.broadcast(m, q, cl).shape)
        if engine_out is EngineOut.NONE:
            phi = np.broadcast_to(np.asarray(0.0 if bank_rad is None else bank_rad), zeros.shape)
            lat = _Lateral(zeros, zeros, zeros, zeros, zeros, phi, zeros)
        else:
            lat = self._oei_lateral(m, q, weight, drag_clean, engine_out, bank_rad,
                                    live_thrust_n, zero_sideslip)
        drag = drag_clean + lat.drag_windmill_n + lat.drag_controls_n
        n_live = self.operative_engines(engine_out)
        sfc, fuel_flow = self._fuel_flow(m, q, atm, drag, n_live)
        available = self.propulsion.available_thrust_n(m, atm, engine_out is not EngineOut.NONE)
        shape = zeros.shape
        return LevelFlight(
            mach=np.broadcast_to(m, shape),
            tas_mps=np.broadcast_to(m * atm.speed_of_sound_mps, shape),
            dynamic_pressure_pa=np.broadcast_to(q, shape),
            weight_n=np.broadcast_to(weight, shape), cl=cl, cd_clean=cd_clean,
            drag_clean_n=drag_clean, drag_windmill_n=np.broadcast_to(lat.drag_windmill_n, shape),
            drag_controls_n=np.broadcast_to(lat.drag_controls_n, shape), drag_n=drag,
            thrust_required_per_engine_n=drag / n_live,
            thrust_available_per_engine_n=np.broadcast_to(available, shape),
            operative_engines=n_live, sfc_per_s=sfc, fuel_flow_kgps=fuel_flow,
            angle_of_attack_rad=lon.angle_of_attack_rad, elevator_rad=lon.elevator_rad,
            sideslip_rad=np.broadcast_to(lat.sideslip_rad, shape),
            aileron_rad=np.broadcast_to(lat.aileron_rad, shape),
            rudder_rad=np.broadcast_to(lat.rudder_rad, shape),
            bank_rad=np.broadcast_to(lat.bank_rad, shape),
            yawing_moment_nm=np.broadcast_to(lat.yawing_moment_nm, shape),
        )

    def _oei_lateral(self, m: np.ndarray, q: np.ndarray, weight: np.ndarray,
                     drag_clean: np.ndarray, engine_out: EngineOut, bank_rad: ArrayLike | None,
                     live_thrust_n: ArrayLike | None, zero_sideslip: bool) -> _Lateral:
        """One engine out: windmilling drag (Eq. 21), the thrust yawing moment (Eq. 22), the
        lateral trim (Eq. 20) and the control drag (Eq. 2, 3, 27), iterated because the live
        engine's thrust must meet the drag the trim itself adds."""
        s = self.wing_area_m2
        drag_wm_physical = q * s * self.aero.windmilling_drag_coefficient(m)   # Eq. 21
        drag_wm = drag_wm_physical if self.variant.windmilling_drag else np.zeros_like(q)
        qsb = q * s * self.span_m
        w_over_qs = weight / (q * s)
        drag_ctrl = np.zeros(np.broadcast(m, q, drag_clean).shape)
        for _ in range(OEI_TRIM_PASSES):
            thrust = (drag_clean + drag_wm + drag_ctrl) if live_thrust_n is None else \
                np.asarray(live_thrust_n, dtype=float)
            yaw = thrust_yawing_moment_nm(thrust, drag_wm_physical, self.engine_arm_m,
                                          engine_out.dead_side_sign)        # Eq. 22
            lat = self._lateral(w_over_qs, yaw / qsb, engine_out, bank_rad, zero_sideslip)
            ctrl = self.aero.control_drag(lat.aileron_rad, lat.rudder_rad,
                                          lat.side_force_coefficient)        # Eq. 2, 3
            drag_ctrl = q * s * ctrl.total                                   # Eq. 27
        return _Lateral(drag_wm, drag_ctrl, lat.sideslip_rad, lat.aileron_rad, lat.rudder_rad,
                        lat.bank_rad, yaw)

    def _fuel_flow(self, m: np.ndarray, q: np.ndarray, atm: Atmosphere, drag: np.ndarray,
                   n_live: int) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 5: SFC at the variant's thrust basis, and the fuel flow SFC x drag / g."""
        if self.variant.sfc_thrust_basis == "zero_lift_drag":
            sfc_thrust = q * self.wing_area_m2 * self.aircraft.aero.cd0_clean / n_live
        else:
            sfc_thrust = drag / n_live
        sfc = self.propulsion.sfc_per_s(m, atm, sfc_thrust)
        return sfc, sfc * drag / G0_MPS2

    def _lateral(self, w_over_qs, cn_t, engine_out: EngineOut, bank_rad, zero_sideslip=False):
        a = self.aircraft.aero
        if zero_sideslip:
            return lateral_trim(a, w_over_qs, cn_t, sideslip_rad=0.0)
        if bank_rad is not None:
            return lateral_trim(a, w_over_qs, cn_t, bank_rad=bank_rad)
        if self.variant.lateral_trim_mode == "bank":
            bank = engine_out.live_side_sign * self.aircraft.limits.bank_toward_live_engine_rad
            return lateral_trim(a, w_over_qs, cn_t, bank_rad=bank)
        return lateral_trim(a, w_over_qs, cn_t, sideslip_rad=0.0)
