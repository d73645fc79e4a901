"""Aerodynamic forces: drag polar (Eq. 1/6), compressibility drag rise (§7.3 item 2),
windmilling-engine drag (Eq. 21) and control-surface trim drag (Eq. 2, 3, 27)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from oei_advisor.aircraft.loader import Aircraft, Variant

# Korn's equation sensitivity of Mdd to lift coefficient, ∂Mdd/∂CL = -1/(10 cos³Λ)
# (Mason, "Transonic aerodynamics of airfoils and wings"), referenced to this CL.
MDD_REFERENCE_CL = 0.5
# Lock's relation: drag creep of 0.002 at Mdd with ΔCD = 20 (M - Mcrit)^4 gives
# Mcrit = Mdd - (0.1/80)^(1/3).
LOCK_OFFSET = (0.1 / 80.0) ** (1.0 / 3.0)


@dataclass(frozen=True)
class ControlDrag:
    """Drag coefficient increments of deflected surfaces, on wing area (Eq. 27 terms)."""

    rudder_profile: np.ndarray
    aileron_profile: np.ndarray
    rudder_induced: np.ndarray
    aileron_induced: np.ndarray

    @property
    def total(self) -> np.ndarray:
        return self.rudder_profile + self.aileron_profile + self.rudder_induced + \
            self.aileron_induced


class Aerodynamics:
    """Drag model of one aircraft and variant."""

    def __init__(self, aircraft: Aircraft, variant: Variant) -> None:
        self.ac = aircraft
        self.variant = variant
        wing = aircraft.geometry.wing
        ail = aircraft.geometry.ailerons
        self.s_ref_m2 = wing.area_m2
        self.span_m = wing.span_m
        # wing panel area spanned by the ailerons (both sides), trapezoidal planform
        cr = wing.root_chord_m
        lam = wing.taper_ratio
        eta0, eta1 = ail.spanwise_start_fraction, ail.spanwise_end_fraction
        chord0 = cr * (1 - (1 - lam) * eta0)
        chord1 = cr * (1 - (1 - lam) * eta1)
        self.aileron_flapped_area_m2 = (chord0 + chord1) * (eta1 - eta0) * wing.span_m / 2
        self.aileron_arm_m = 0.5 * (eta0 + eta1) * wing.span_m / 2
        per_cl = 1.0 / (10.0 * np.cos(wing.sweep_quarter_chord_rad) ** 3)
        self._mcrit_terms = (float(per_cl), float(variant.drag_divergence_mach +
                                                  per_cl * MDD_REFERENCE_CL - LOCK_OFFSET))

    @property
    def critical_mach_terms(self) -> tuple[float, float]:
        """Mcrit = at_zero_cl - per_cl x CL: (per_cl, at_zero_cl), Korn's lift dependence of
        Mdd less Lock's offset (the sim's drag rise uses the same)."""
        return self._mcrit_terms

    # -- clean polar ------------------------------------------------------------------------
    def wave_drag_coefficient(self, mach: ArrayLike, cl: ArrayLike) -> np.ndarray:
        """Compressibility drag rise (thesis §7.3 item 2): Lock's 20 (M - Mcrit)^4 law with
        Korn's lift dependence of Mdd. Zero in the ``thesis`` variant."""
        m = np.asarray(mach, dtype=float)
        if not self.variant.compressibility_drag:
            return np.zeros(np.broadcast(m, np.asarray(cl)).shape)
        # Mcrit = Mdd(CL) - Lock offset, Mdd(CL) = Mdd,ref - (CL - CL_ref)/(10 cos³Λ)
        per_cl, at_zero_cl = self._mcrit_terms
        excess = np.maximum(m - at_zero_cl + per_cl * np.asarray(cl), 0.0)
        a = self.ac.aero
        if a.wave_drag_exponent == 4.0:
            e2 = excess * excess
            return a.wave_drag_coefficient * (e2 * e2)
        return a.wave_drag_coefficient * excess**a.wave_drag_exponent

    def clean_drag_coefficient(self, cl: ArrayLike, mach: ArrayLike) -> np.ndarray:
        """CD = CD0 + K CL² (Eq. 6, Table 9 clean) + wave drag."""
        a = self.ac.aero
        cl = np.asarray(cl, dtype=float)
        polar = a.cd0_clean + a.k_induced_clean * (cl * cl)
        if not self.variant.compressibility_drag:
            return polar
        return polar + self.wave_drag_coefficient(mach, cl)

    # -- windmilling engine ---------------------------------------------------------------
    def windmilling_drag_coefficient(self, mach: ArrayLike) -> np.ndarray:
        """Eq. 21 (Torenbeek App. F): drag of one windmilling engine, on wing area.

        CD_wme S = 0.0785 di² + 2/(1 + 0.16 M²) · (π/4) dn² · (Vn/V)(1 - Vn/V)

        dn is the nozzle exit diameter in Torenbeek; the thesis prints the inlet diameter in
        both terms, which the ``thesis`` variant keeps (``windmill_uses_nozzle_diameter``).
        """
        p = self.ac.propulsion
        m = np.asarray(mach, dtype=float)
        di2 = p.inlet_diameter_m**2
        dn2 = p.nozzle_diameter_m**2 if self.variant.windmill_uses_nozzle_diameter else di2
        r = p.windmill_nozzle_velocity_ratio
        area = 0.0785 * di2 + 2.0 / (1.0 + 0.16 * m**2) * (np.pi / 4.0) * dn2 * r * (1.0 - r)
        return area / self.s_ref_m2

    # -- deflected controls -----------------------------------------------------------------
    def _profile_increment(self, deflection_rad: ArrayLike) -> np.ndarray:
        """ΔCdp of a plain flap vs deflection (the thesis's Fig. 33, as k δ²)."""
        return self.ac.aero.plain_flap_profile_drag_per_rad2 * np.asarray(deflection_rad) ** 2

    def control_drag_weights(self) -> tuple[float, float, float]:
        """(w_r, w_a, w_y) with ΔCD = w_r δr² + w_a δa² + w_y CY², the same Eq. 2/3/27 terms as
        :meth:`control_drag` written as one quadratic form: the OEI trim solves it in closed
        form (:mod:`oei_advisor.perf.trim`)."""
        g = self.ac.geometry
        a = self.ac.aero
        s = self.s_ref_m2
        fin = g.vertical_tail
        k = a.plain_flap_profile_drag_per_rad2
        w_r = k * np.cos(fin.sweep_quarter_chord_rad) * fin.area_m2 / s
        panel = s * self.span_m * a.cl_delta_a_per_rad / (self.aileron_arm_m *
                                                            self.aileron_flapped_area_m2)
        w_a = k * np.cos(g.wing.sweep_quarter_chord_rad) * self.aileron_flapped_area_m2 / s + \
            a.k_induced_clean * panel**2 * self.aileron_flapped_area_m2 / s
        w_y = (s / fin.area_m2) ** 2 / (np.pi * a.surface_span_efficiency * fin.aspect_ratio) * \
            fin.area_m2 / s
        return float(w_r), float(w_a), float(w_y)

    def control_drag(
        self, aileron_rad: ArrayLike, rudder_rad: ArrayLike, side_force_coefficient: ArrayLike
    ) -> ControlDrag:
        """Trim drag of aileron and rudder deflections, Eq. 2, 3 and 27.

        Profile (Eq. 2): ΔCD = ΔCdp(δ) cos Λ · S_flapped/S, for both ailerons and the rudder.
        Induced (Eq. 3): ΔCD = K_s ΔCL_s² · S_s/S, with ΔCL_s the lift coefficient the surface
        carries on its own area: for the fin, the total side force; for each aileron panel, the
        lift that makes the rolling moment C_l,δa·δa.
        """
        g = self.ac.geometry
        a = self.ac.aero
        e = a.surface_span_efficiency
        s = self.s_ref_m2
        da = np.asarray(aileron_rad, dtype=float)
        dr = np.asarray(rudder_rad, dtype=float)
        fin = g.vertical_tail
        rudder_profile = (
            self._profile_increment(dr) * np.cos(fin.sweep_quarter_chord_rad) * fin.area_m2 / s
        )
        aileron_profile = (
            self._profile_increment(da)
            * np.cos(g.wing.sweep_quarter_chord_rad)
            * self.aileron_flapped_area_m2
            / s
        )
        cl_fin = np.asarray(side_force_coefficient) * s / fin.area_m2
        rudder_induced = cl_fin**2 / (np.pi * e * fin.aspect_ratio) * fin.area_m2 / s
        roll_coefficient = a.cl_delta_a_per_rad * da
        cl_panel = s * self.span_m * roll_coefficient / (
            self.aileron_arm_m * self.aileron_flapped_area_m2
        )
        aileron_induced = a.k_induced_clean * cl_panel**2 * self.aileron_flapped_area_m2 / s
        return ControlDrag(rudder_profile, aileron_profile, rudder_induced, aileron_induced)
