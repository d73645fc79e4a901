"""Speed envelope and altitude capability: Vstall (Eq. 14), Vmca (Eq. 26), Vmin/Vmax from
thrust available = drag (§4.8.1, §5.5), the certified Vmo/Mmo, and the ceiling / drift-down
altitude."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from oei_advisor.perf.atmosphere import G0_MPS2, Atmosphere, isa, mach_from_cas
from oei_advisor.perf.model import EngineOut, PerformanceModel

MACH_FLOOR = 0.10                  # lowest Mach the sweeps consider
VMCA_GRID_POINTS = 341
CEILING_SEARCH_M = (0.0, 13_000.0)
CEILING_LEVELS = 14
CEILING_MACH_POINTS = 48


@dataclass(frozen=True)
class SpeedEnvelope:
    """Envelope at one altitude and mass. Mach numbers; NaN where a limit does not exist."""

    stall_mach: float
    vmca_mach: float
    min_level_mach: float          # Vmin: low-speed thrust = drag crossing (NaN: none above floor)
    max_level_mach: float          # high-speed thrust = drag crossing, or the sweep cap
    max_level_capped: bool         # that is the variant's sweep cap, not a crossing
    speed_of_sound_mps: float
    max_operating_mach: float = float("inf")   # the lower of Mmo and Vmo (CAS) here

    @property
    def level_flight_possible(self) -> bool:
        return bool(np.isfinite(self.max_level_mach))

    @property
    def max_speed_mach(self) -> float:
        """Vmax as advised: the lower of thrust = drag and Vmo/Mmo (a hard limit)."""
        return float(min(self.max_level_mach, self.max_operating_mach))

    @property
    def max_speed_limit(self) -> str:
        """What sets :attr:`max_speed_mach`: "thrust", "vmo_mmo" or "sweep"."""
        if self.max_operating_mach < self.max_level_mach:
            return "vmo_mmo"
        return "sweep" if self.max_level_capped else "thrust"

    @property
    def lowest_usable_mach(self) -> float:
        """The slowest speed that is above stall, above Vmca and sustainable."""
        candidates = [self.stall_mach, self.min_level_mach, self.vmca_mach, MACH_FLOOR]
        return float(np.nanmax(np.asarray(candidates, dtype=float)))


def max_operating_mach(model: PerformanceModel, altitude_m: ArrayLike) -> np.ndarray:
    """The certified limit as a Mach number: min(Mmo, Mach of Vmo CAS at this altitude)."""
    lim = model.aircraft.speed_limits
    vmo_mach = mach_from_cas(lim.vmo_cas_mps, isa(altitude_m).pressure_pa)
    return np.minimum(vmo_mach, lim.mmo)


def stall_tas_mps(model: PerformanceModel, altitude_m: ArrayLike, mass_kg: ArrayLike,
                  load_factor: ArrayLike = 1.0) -> np.ndarray:
    """Eq. 14: Vs = sqrt(2 n W / (ρ S CLmax)), clean CLmax."""
    atm = isa(altitude_m)
    w = np.asarray(mass_kg) * G0_MPS2 * np.asarray(load_factor)
    return np.sqrt(2 * w / (atm.density_kgpm3 * model.wing_area_m2 *
                            model.aircraft.aero.cl_max_clean))


def vmca_closed_form_tas_mps(model: PerformanceModel, altitude_m: ArrayLike) -> np.ndarray:
    """Eq. 26: Vmca = sqrt(2 N_Twme / (ρ |Cnδr| δr,max S b)).

    N_Twme = (T + D_wme)·l_e with T the live engine's thrust available at the variant's
    ``vmca_thrust_mach`` (the thesis uses M 0.2) and D_wme = q S CD_wme, solved for q.
    """
    atm = isa(altitude_m)
    a = model.aircraft.aero
    m_ref = model.variant.vmca_thrust_mach
    thrust = model.propulsion.available_thrust_n(m_ref, atm, one_engine_out=True)
    rudder_power = abs(a.cn_delta_r_per_rad) * model.aircraft.limits.rudder_rad
    cd_wm = model.aero.windmilling_drag_coefficient(m_ref)
    q = thrust * model.engine_arm_m / (
        model.wing_area_m2 * (rudder_power * model.span_m - cd_wm * model.engine_arm_m)
    )
    return np.sqrt(2 * q / atm.density_kgpm3)


def best_glide_tas_mps(model: PerformanceModel, altitude_m: float, mach: float,
                       mass_kg: float) -> float:
    """Both engines out: the speed of best lift/drag, clean, both engines windmilling (Eq. 6
    with CD0 raised by two engines' Eq. 21 windmilling drag): CL = sqrt(CD0' / K)."""
    a = model.aircraft.aero
    atm = isa(altitude_m)
    cd0 = a.cd0_clean + 2 * float(model.aero.windmilling_drag_coefficient(mach))
    cl = np.sqrt(cd0 / a.k_induced_clean)
    w = mass_kg * G0_MPS2
    return float(np.sqrt(2 * w / (float(atm.density_kgpm3) * model.wing_area_m2 * cl)))


def _control_excess(model: PerformanceModel, mach: ArrayLike, altitude_m: float, mass_kg: float,
                    engine_out: EngineOut, bank_rad: float | None, atm: Atmosphere) -> np.ndarray:
    """max(|δr|/δr,max, |δa|/δa,max) - 1 with the live engine at its full rating."""
    thrust = model.propulsion.available_thrust_n(mach, atm, one_engine_out=True)
    lf = model.level_flight(mach, altitude_m, mass_kg, engine_out, atm=atm, bank_rad=bank_rad,
                            live_thrust_n=thrust)
    lim = model.aircraft.limits
    return np.maximum(np.abs(lf.rudder_rad) / lim.rudder_rad,
                      np.abs(lf.aileron_rad) / lim.aileron_rad) - 1.0


def vmca_lateral_tas_mps(model: PerformanceModel, altitude_m: float, mass_kg: float,
                         engine_out: EngineOut = EngineOut.RIGHT,
                         bank_rad: float | None = None) -> float:
    """Vmca from the Eq. 20 trim: the lowest speed at which rudder and aileron, within their
    limits, hold straight flight with the live engine at full rating (the variant's OEI
    rating) and the configured bank toward it (or ``bank_rad``)."""
    if engine_out is EngineOut.NONE:
        return float("nan")
    atm = isa(altitude_m)
    grid = np.linspace(0.05, 0.9, VMCA_GRID_POINTS)
    excess = _control_excess(model, grid, altitude_m, mass_kg, engine_out, bank_rad, atm)
    ok = excess <= 0
    if not ok.any():
        return float("inf")
    first = int(np.argmax(ok))
    if first == 0:
        return float(grid[0] * atm.speed_of_sound_mps)
    # the control excess is smooth in Mach: linear interpolation on the 0.0025-Mach grid
    m0, m1 = grid[first - 1], grid[first]
    e0, e1 = excess[first - 1], excess[first]
    root = m0 + (m1 - m0) * e0 / (e0 - e1)
    return float(root * atm.speed_of_sound_mps)


def vmca_tas_mps(model: PerformanceModel, altitude_m: float, mass_kg: float,
                 engine_out: EngineOut = EngineOut.RIGHT) -> float:
    """Vmca by the variant's method (closed form Eq. 26, or the lateral-trim solution)."""
    if engine_out is EngineOut.NONE:
        return float("nan")
    if model.variant.vmca_method == "closed_form":
        return float(vmca_closed_form_tas_mps(model, altitude_m))
    return vmca_lateral_tas_mps(model, altitude_m, mass_kg, engine_out)


def _crossings(grid: np.ndarray, f: np.ndarray) -> tuple[float, float, bool]:
    """Low and high zero crossings of f (positive = sustainable) on a grid, interpolated."""
    pos = f >= 0
    if not pos.any():
        return float("nan"), float("nan"), False
    i0 = int(np.argmax(pos))
    i1 = len(pos) - 1 - int(np.argmax(pos[::-1]))
    if i0 == 0:
        low = float("nan")                     # sustainable down to the floor
    else:
        low = float(grid[i0 - 1] + (grid[i0] - grid[i0 - 1]) * -f[i0 - 1] / (f[i0] - f[i0 - 1]))
    if i1 == len(pos) - 1:
        return low, float(grid[-1]), True
    high = float(grid[i1] + (grid[i1 + 1] - grid[i1]) * f[i1] / (f[i1] - f[i1 + 1]))
    return low, high, False


def speed_envelope(model: PerformanceModel, altitude_m: float, mass_kg: float,
                   engine_out: EngineOut = EngineOut.NONE, n_grid: int = 120) -> SpeedEnvelope:
    """Vstall, Vmca, Vmin and Vmax at one altitude and mass (Tables 11, 13, 14)."""
    atm = isa(altitude_m)
    a = float(atm.speed_of_sound_mps)
    grid = np.linspace(MACH_FLOOR, model.variant.sweep_max_mach, n_grid)
    lf = model.level_flight(grid, altitude_m, mass_kg, engine_out, atm=atm)
    low, high, capped = _crossings(grid, lf.excess_thrust_n)
    return SpeedEnvelope(
        stall_mach=float(stall_tas_mps(model, altitude_m, mass_kg)) / a,
        vmca_mach=vmca_tas_mps(model, altitude_m, mass_kg, engine_out) / a,
        min_level_mach=low, max_level_mach=high, max_level_capped=capped,
        speed_of_sound_mps=a, max_operating_mach=float(max_operating_mach(model, altitude_m)),
    )


def max_excess_thrust_n(model: PerformanceModel, altitude_m: float, mass_kg: float,
                        engine_out: EngineOut, n_grid: int = 60,
                        delta_isa_k: float = 0.0) -> tuple[float, float]:
    """Largest thrust-minus-drag over Mach at one altitude, and the Mach where it occurs."""
    atm = isa(altitude_m, delta_isa_k)
    stall = float(stall_tas_mps(model, altitude_m, mass_kg) / atm.speed_of_sound_mps)
    grid = np.linspace(max(stall, MACH_FLOOR), model.variant.sweep_max_mach, n_grid)
    excess = model.level_flight(grid, altitude_m, mass_kg, engine_out, atm=atm).excess_thrust_n
    i = int(np.argmax(excess))
    return float(excess[i]), float(grid[i])


def ceiling_m(model: PerformanceModel, mass_kg: float, engine_out: EngineOut = EngineOut.NONE,
              residual_climb_mps: float = 0.0, delta_isa_k: float = 0.0) -> float:
    """Highest pressure altitude at which level flight (plus an optional residual rate of climb,
    e.g. 100 ft/min as in the flight manual's OEI altitude capability) can be sustained.
    Returns 0 when even sea level cannot be held (a -inf would hide the reason)."""
    weight = mass_kg * G0_MPS2

    def margins(levels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Best excess thrust (less the residual-climb force) at each level, and its Mach."""
        atm = isa(levels[:, None], delta_isa_k)
        stall = stall_tas_mps(model, levels, mass_kg) / atm.speed_of_sound_mps[:, 0]
        frac = np.linspace(0.0, 1.0, CEILING_MACH_POINTS)
        lo = np.maximum(stall, MACH_FLOOR)[:, None]
        mach = lo + (model.variant.sweep_max_mach - lo) * frac[None, :]
        lf = model.level_flight(mach, levels[:, None], mass_kg, engine_out, atm=atm)
        margin = lf.excess_thrust_n - weight * residual_climb_mps / lf.tas_mps
        best = np.argmax(margin, axis=1)
        rows = np.arange(levels.size)
        return margin[rows, best], mach[rows, best]

    lo, hi = CEILING_SEARCH_M
    for _ in range(3):                       # coarse, then two zooms around the crossing
        levels = np.linspace(lo, hi, CEILING_LEVELS)
        values, _ = margins(levels)
        if values[0] < 0:
            return float(lo) if lo > CEILING_SEARCH_M[0] else 0.0
        if values[-1] >= 0:
            return float(hi)
        k = int(np.argmax(values < 0))
        lo, hi = levels[k - 1], levels[k]
    v0, v1 = margins(np.array([lo, hi]))[0]
    return float(lo + (hi - lo) * v0 / (v0 - v1))


@dataclass(frozen=True)
class DriftDown:
    holdable: bool
    target_altitude_m: float      # the level-off altitude (= ceiling) when not holdable
    target_mach: float            # speed of the best excess thrust at the target (≈ best L/D)
    target_tas_mps: float = float("nan")   # that speed as TAS at the TARGET altitude


def drift_down(model: PerformanceModel, altitude_m: float, mass_kg: float,
               engine_out: EngineOut, residual_climb_mps: float = 0.0,
               ceiling: float | None = None) -> DriftDown:
    """Whether the present altitude can be held; if not, where to level off and how fast."""
    if ceiling is None:
        ceiling = ceiling_m(model, mass_kg, engine_out, residual_climb_mps)
    if altitude_m <= ceiling:
        return DriftDown(True, float("nan"), float("nan"))
    _, mach = max_excess_thrust_n(model, ceiling, mass_kg, engine_out)
    mach = float(min(mach, max_operating_mach(model, ceiling)))
    return DriftDown(False, ceiling, mach, mach * float(isa(ceiling).speed_of_sound_mps))
