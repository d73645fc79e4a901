"""PNG figures to set beside the thesis's (``oei-perf plot --out DIR``). Axes are in the units
the thesis plots use (knots, feet, degrees, nm, hours): these are for people."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from oei_advisor.aircraft.loader import Aircraft
from oei_advisor.perf.atmosphere import FT_TO_M, KT_TO_MPS, NM_TO_M, isa
from oei_advisor.perf.cruise import breguet
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.turning import sustained_turn

MTOW = 62820.0
FINAL = MTOW - 0.9 * 14410.0
AEO_ALTITUDES_FT = (0, 5000, 10000, 20000, 30000, 35000)
OEI_ALTITUDES_FT = (0, 5000, 10000, 12000)


def _save(fig, out: Path, name: str) -> Path:
    path = out / name
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _atm(ft: float, dt: float):
    return isa(ft * FT_TO_M, dt)


def _kt(model: PerformanceModel, mach: np.ndarray, ft: float, dt: float) -> np.ndarray:
    return mach * _atm(ft, dt).speed_of_sound_mps / KT_TO_MPS


def write_all(aircraft: Aircraft, out_dir: str | Path, variant: str = "corrected",
              delta_isa_k: float = 0.0) -> list[Path]:
    """Every figure, each beside the thesis figure it reproduces (on a day ``delta_isa_k``
    from ISA; the thesis's are ISA); returns the PNG paths."""
    dt = float(delta_isa_k)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    m = PerformanceModel(aircraft, variant)
    mach = np.linspace(0.15, m.variant.sweep_max_mach, 120)
    paths = [_save(_thrust_sfc(m, mach, dt), out, "fig17_18_thrust_sfc.png")]
    for eo, alts, tag in ((EngineOut.NONE, AEO_ALTITUDES_FT, "23_24_aeo"),
                          (EngineOut.RIGHT, OEI_ALTITUDES_FT, "41_42_oei")):
        paths.append(_save(_range_endurance(m, mach, eo, alts, dt), out,
                           f"fig{tag}_range_endurance.png"))
    paths.append(_save(_thrust_drag(m, mach, dt), out, "fig37_40_thrust_drag.png"))
    paths.append(_save(_trim(m, mach, dt), out, "fig25_26_35_36_trim.png"))
    paths.append(_save(_turning(m, mach, dt), out, "fig61_67_turning.png"))
    return paths


def _thrust_sfc(m: PerformanceModel, mach: np.ndarray, dt: float = 0.0):
    """Figures 17/18: thrust available (2 engines) and SFC."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for ft in (0, 10000, 20000, 30000, 36000):
        atm = _atm(ft, dt)
        thrust = 2 * m.propulsion.available_thrust_n(mach, atm)
        ax1.plot(mach, thrust / 1e3, label=f"{ft} ft")
        sfc = m.propulsion.sfc_per_h(mach, atm, thrust / 2)
        ax2.plot(mach, sfc, label=f"{ft} ft")
    ax1.set(xlabel="Mach", ylabel="thrust available, 2 engines (kN)", title="Fig. 17: thrust")
    ax2.set(xlabel="Mach", ylabel="SFC at max cruise (1/h)", title="Fig. 18: SFC")
    ax1.legend()
    ax2.legend()
    return fig


def _range_endurance(m: PerformanceModel, mach: np.ndarray, eo: EngineOut, alts, dt: float = 0.0):
    """Figures 23/24 (AEO) and 41/42 (OEI): range and endurance vs speed."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for ft in alts:
        h = ft * FT_TO_M
        res = breguet(m, mach, h, MTOW, FINAL, eo, delta_isa_k=dt)
        lf = m.level_flight(mach, h, MTOW, eo, atm=_atm(ft, dt))
        ok = lf.excess_thrust_n >= 0
        kt = _kt(m, mach, ft, dt)
        ax1.plot(kt[ok], res.range_m[ok] / NM_TO_M, label=f"{ft} ft")
        ax2.plot(kt[ok], res.endurance_s[ok] / 3600, label=f"{ft} ft")
    label = "AEO" if eo is EngineOut.NONE else "OEI (right engine out)"
    ax1.set(xlabel="KTAS", ylabel="range (nm)", title=f"range vs speed, {label}")
    ax2.set(xlabel="KTAS", ylabel="endurance (h)", title=f"endurance vs speed, {label}")
    ax1.legend()
    ax2.legend()
    return fig


def _thrust_drag(m: PerformanceModel, mach: np.ndarray, dt: float = 0.0):
    """Figures 37-40: thrust available vs drag, AEO and OEI."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    for ax, ft in zip(axes.flat, (20000, 10000, 5000, 0), strict=True):
        h = ft * FT_TO_M
        aeo = m.level_flight(mach, h, MTOW, EngineOut.NONE, atm=_atm(ft, dt))
        oei = m.level_flight(mach, h, MTOW, EngineOut.RIGHT, atm=_atm(ft, dt))
        kt = _kt(m, mach, ft, dt)
        ax.plot(kt, 2 * aeo.thrust_available_per_engine_n / 1e3, label="thrust, 2 engines")
        ax.plot(kt, oei.thrust_available_per_engine_n / 1e3, label="thrust, 1 engine")
        ax.plot(kt, aeo.drag_n / 1e3, label="drag AEO")
        ax.plot(kt, oei.drag_n / 1e3, label="drag OEI (trim + windmilling)")
        floor = float(np.nanmin(aeo.drag_n)) / 1e3
        ax.set(xlabel="KTAS", ylabel="kN", title=f"Fig. 37-40: {ft} ft, MTOW",
               ylim=(0.5 * floor, 3.2 * floor))
        ax.legend(fontsize=7)
    return fig


def _trim(m: PerformanceModel, mach: np.ndarray, dt: float = 0.0):
    """Figures 25/26 (AEO α, δe) and 35/36 (OEI rudder, aileron, bank)."""
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    for ft in (0, 5000, 10000):
        h = ft * FT_TO_M
        kt = _kt(m, mach, ft, dt)
        aeo = m.level_flight(mach, h, MTOW, EngineOut.NONE, atm=_atm(ft, dt))
        oei = m.level_flight(mach, h, MTOW, EngineOut.RIGHT, atm=_atm(ft, dt))
        axes[0].plot(kt, np.degrees(aeo.angle_of_attack_rad), label=f"α {ft} ft")
        axes[0].plot(kt, np.degrees(aeo.elevator_rad), "--", label=f"δe {ft} ft")
        axes[1].plot(kt, np.degrees(oei.rudder_rad), label=f"δr {ft} ft")
        axes[1].plot(kt, np.degrees(oei.aileron_rad), "--", label=f"δa {ft} ft")
        axes[2].plot(kt, np.degrees(oei.bank_rad), label=f"φ {ft} ft")
    axes[0].set(xlabel="KTAS", ylabel="deg", title="Fig. 25/26: trim α and elevator")
    axes[1].set(xlabel="KTAS", ylabel="deg", title="Fig. 35: OEI rudder and aileron")
    axes[2].set(xlabel="KTAS", ylabel="deg", title="Fig. 36: OEI bank")
    for ax in axes:
        ax.legend(fontsize=7)
        ax.set_ylim(-30, 30)
    return fig


def _turning(m: PerformanceModel, mach: np.ndarray, dt: float = 0.0):
    """Figures 61-67: load factor, radius, rate (AEO and OEI)."""
    fig, axes = plt.subplots(2, 3, figsize=(14, 8))
    for row, eo in enumerate((EngineOut.NONE, EngineOut.RIGHT)):
        for ft in (0, 5000, 10000):
            t = sustained_turn(m, mach, ft * FT_TO_M, MTOW, eo, dt)
            kt = _kt(m, mach, ft, dt)
            ok = t.load_factor > 1.0
            axes[row, 0].plot(kt, t.load_factor, label=f"{ft} ft")
            axes[row, 1].plot(kt[ok], t.radius_m[ok], label=f"{ft} ft")
            axes[row, 2].plot(kt[ok], np.degrees(t.rate_radps[ok]), label=f"{ft} ft")
        tag = "AEO (Fig. 61-64)" if eo is EngineOut.NONE else "OEI (Fig. 65-67)"
        axes[row, 0].set(xlabel="KTAS", ylabel="load factor", title=f"sustained n, {tag}")
        axes[row, 1].set(xlabel="KTAS", ylabel="radius (m)", title=f"turn radius, {tag}",
                         ylim=(0, 15000))
        axes[row, 2].set(xlabel="KTAS", ylabel="deg/s", title=f"turn rate, {tag}")
        for ax in axes[row]:
            ax.legend(fontsize=7)
    return fig
