"""JSBSim's bundled Boeing 737 as the simulated aircraft, in SI.

Security: the bundled ``737.xml`` opens a telnet input on port 5137 and a socket input on 5139
when it loads. :func:`prepare_aircraft_dir` writes a cleaned copy of the aircraft directory at
run time (no ``<input>`` and no socket ``<output>`` elements), taken from the installed ``jsbsim``
package, and adds a payload point mass so a gross mass can be set. JSBSim's own files are never
committed to this project.

Engine failure: ``seized`` plus fuel ``cutoff`` survives a re-trim and burns no fuel (a probe
showed ``set-running 0`` alone does nothing once the engine runs); restore clears both and
restarts the engine.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import sys
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import jsbsim

from oei_advisor.perf.atmosphere import (
    G0_MPS2,
    LAPSE_KPM,
    P0_PA,
    P_TROPOPAUSE_PA,
    R_AIR_JPKGK,
    T0_K,
    T_TROPOPAUSE_K,
    TROPOPAUSE_M,
)
from oei_advisor.units import FT_TO_M, KT_TO_MPS

LB_TO_KG = 0.45359237
PSF_TO_PA = 47.880258889
RANKINE_TO_K = 5.0 / 9.0
SLUGFT3_TO_KGM3 = 515.378818
LBF_TO_N = 4.4482216152605
AIRCRAFT = "737-300"          # the calibrated 737-300 shipped in jsbsim_aircraft/ (default)
STOCK_AIRCRAFT = "737"        # JSBSim's own 737, unchanged but for the safety cleaning
AIRCRAFT_CHOICES = (AIRCRAFT, STOCK_AIRCRAFT)
SHIPPED_AIRCRAFT_DIR = Path(__file__).with_name("jsbsim_aircraft")
ENGINE_COUNT = 2
NATIVE_RATE_HZ = 120.0


def pressure_altitude_m(pressure_pa: float) -> float:
    """Scalar ISA pressure altitude (the vectorised one costs 13 µs a call at 50 Hz)."""
    if pressure_pa >= P_TROPOPAUSE_PA:
        exponent = -LAPSE_KPM * R_AIR_JPKGK / G0_MPS2
        return (T0_K / -LAPSE_KPM) * (1.0 - (pressure_pa / P0_PA) ** exponent)
    return TROPOPAUSE_M - R_AIR_JPKGK * T_TROPOPAUSE_K / G0_MPS2 * math.log(
        pressure_pa / P_TROPOPAUSE_PA)


def prepare_aircraft_dir(workdir: str | Path | None = None, aircraft: str = AIRCRAFT,
                         source: str | Path | None = None) -> Path:
    """Write the aircraft directory JSBSim loads from; returns the aircraft path (…/aircraft).

    ``737-300``: the calibrated aircraft shipped with the project, copied as it is (it has no
    ``<input>``/socket ``<output>`` and has the payload mass; ``source`` overrides where it is
    copied from: the sim calibration flies candidates). ``737``: JSBSim's own, cleaned."""
    if aircraft not in AIRCRAFT_CHOICES:
        raise ValueError(f"aircraft {aircraft!r}: expected one of {AIRCRAFT_CHOICES}")
    base = Path(workdir) if workdir else Path(tempfile.mkdtemp(prefix="oei_jsbsim_"))
    if aircraft == AIRCRAFT:
        source = Path(source) if source is not None else SHIPPED_AIRCRAFT_DIR / AIRCRAFT
        for path in source.rglob("*.xml"):
            dest = base / "aircraft" / AIRCRAFT / path.relative_to(source)
            dest.parent.mkdir(parents=True, exist_ok=True)
            dest.write_bytes(path.read_bytes())
        return base / "aircraft"
    root = Path(jsbsim.get_default_root_dir())
    target = base / "aircraft" / STOCK_AIRCRAFT
    target.mkdir(parents=True, exist_ok=True)
    tree = ET.parse(root / "aircraft" / STOCK_AIRCRAFT / f"{STOCK_AIRCRAFT}.xml")
    fdm = tree.getroot()
    for tag in ("input", "output"):
        for element in fdm.findall(tag):
            fdm.remove(element)
    balance = fdm.find("mass_balance")
    if balance is None:
        raise RuntimeError("737.xml has no mass_balance section")
    cg = balance.find("location")
    payload = ET.SubElement(balance, "pointmass", name="payload")
    ET.SubElement(payload, "weight", unit="LBS").text = "0"
    loc = ET.SubElement(payload, "location", unit="IN")
    for axis in ("x", "y", "z"):
        value = cg.find(axis).text if cg is not None and cg.find(axis) is not None else "0"
        ET.SubElement(loc, axis).text = value
    tree.write(target / f"{STOCK_AIRCRAFT}.xml")
    for extra in (root / "aircraft" / STOCK_AIRCRAFT).glob("*.xml"):
        if extra.name != f"{STOCK_AIRCRAFT}.xml":
            (target / extra.name).write_bytes(extra.read_bytes())
    return base / "aircraft"


_LIBC = ctypes.CDLL(None)


VERBOSE_ENV = "OEI_JSBSIM_VERBOSE"     # set (to 1) by the tools' --verbose


def jsbsim_verbose(on: bool = True) -> None:
    """Let JSBSim's banner, load and trim messages through (to stderr), here and in the
    processes this one starts."""
    os.environ[VERBOSE_ENV] = "1" if on else "0"


@contextlib.contextmanager
def _jsbsim_chatter() -> Iterator[None]:
    """JSBSim prints its banner, its load messages and a failed trim's explanation on the C
    stdout, which would corrupt a tool's output (JSON, tables): they go to /dev/null, or to
    stderr with ``--verbose`` (OEI_JSBSIM_VERBOSE=1)."""
    sys.stdout.flush()
    saved = os.dup(1)
    verbose = os.environ.get(VERBOSE_ENV, "0") == "1"
    sink = os.dup(2) if verbose else os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(sink, 1)
        yield
    finally:
        sys.stdout.flush()
        _LIBC.fflush(None)       # JSBSim's std::cout writes through C stdio: flush it here
        os.dup2(saved, 1)
        os.close(saved)
        os.close(sink)


@dataclass(frozen=True)
class InitialConditions:
    altitude_m: float = 3048.0
    mach: float = 0.45
    cas_mps: float = float("nan")       # used instead of Mach when finite
    heading_rad: float = math.radians(90.0)
    gross_mass_kg: float = 60_000.0
    fuel_mass_kg: float = 10_000.0
    isa_deviation_k: float = 0.0        # the day: JSBSim's standard atmosphere's delta-T
    latitude_rad: float = float("nan")  # WGS-84 geodetic; NaN: JSBSim's own start (0, 0)
    longitude_rad: float = float("nan")


@dataclass(frozen=True)
class EngineReading:
    running: bool
    n1_fraction: float
    fuel_flow_kgps: float
    thrust_n: float
    failed: bool


@dataclass(frozen=True)
class SimState:
    """One sample of the simulated aircraft, SI (REP-103 angles: radians)."""

    time_s: float
    pressure_altitude_m: float
    static_pressure_pa: float
    static_temperature_k: float
    density_kgpm3: float
    true_airspeed_mps: float
    calibrated_airspeed_mps: float
    mach: float
    angle_of_attack_rad: float
    sideslip_rad: float
    roll_rad: float
    pitch_rad: float
    heading_rad: float
    vertical_speed_mps: float
    roll_rate_radps: float
    pitch_rate_radps: float
    yaw_rate_radps: float
    engines: tuple[EngineReading, ...]
    fuel_mass_kg: float
    gross_mass_kg: float
    rudder_rad: float
    aileron_rad: float
    elevator_rad: float
    latitude_deg: float = float("nan")      # WGS-84 geodetic (JSBSim's own position)
    longitude_deg: float = float("nan")


class Jsbsim737:
    """The JSBSim 737 flown by our own controls (no JSBSim autopilot)."""

    def __init__(self, ic: InitialConditions | None = None, workdir: str | Path | None = None,
                 aircraft: str = AIRCRAFT, source: str | Path | None = None):
        self.aircraft = aircraft
        self.aircraft_path = prepare_aircraft_dir(workdir, aircraft, source)
        root = jsbsim.get_default_root_dir()
        with _jsbsim_chatter():
            self.fdm = jsbsim.FGFDMExec(None)
            self.fdm.set_debug_level(0)
            self.fdm.set_aircraft_path(str(self.aircraft_path))
            self.fdm.set_engine_path(os.path.join(root, "engine"))
            self.fdm.set_systems_path(os.path.join(root, "systems"))
            loaded = self.fdm.load_model(aircraft)
        if not loaded:
            raise RuntimeError(f"JSBSim could not load the {aircraft}")
        self.dt_s = self.fdm.get_delta_t()
        self.failed = [False] * ENGINE_COUNT
        self.empty_mass_kg = self.fdm["inertia/empty-weight-lbs"] * LB_TO_KG
        self.fuel_capacity_kg = sum(self._tank_capacity_lbs(i) for i in range(3)) * LB_TO_KG
        self.initialise(ic or InitialConditions())

    def _tank_capacity_lbs(self, i: int) -> float:
        # pct-full = contents / capacity
        contents = self.fdm[f"propulsion/tank[{i}]/contents-lbs"]
        pct = self.fdm[f"propulsion/tank[{i}]/pct-full"]
        return contents / (pct / 100.0) if pct > 0 else 0.0

    # -- set-up --------------------------------------------------------------------------
    def initialise(self, ic: InitialConditions) -> None:
        f = self.fdm
        fuel_lbs = ic.fuel_mass_kg / LB_TO_KG
        caps = [self._tank_capacity_lbs(i) for i in range(3)]
        total_cap = sum(caps)
        if not 0 <= fuel_lbs <= total_cap:
            raise ValueError(f"fuel {ic.fuel_mass_kg:.0f} kg outside 0..{total_cap * LB_TO_KG:.0f}")
        # wing tanks first, then the centre tank
        remaining = fuel_lbs
        for i in (0, 1):
            share = min(remaining / (2 - i), caps[i])
            f[f"propulsion/tank[{i}]/contents-lbs"] = share
            remaining -= share
        f["propulsion/tank[2]/contents-lbs"] = max(remaining, 0.0)
        payload_kg = ic.gross_mass_kg - self.empty_mass_kg - ic.fuel_mass_kg
        if payload_kg < 0:
            raise ValueError(f"gross mass {ic.gross_mass_kg:.0f} kg is below empty + fuel "
                             f"({self.empty_mass_kg + ic.fuel_mass_kg:.0f} kg)")
        f["inertia/pointmass-weight-lbs[0]"] = payload_kg / LB_TO_KG
        # the temperature bias of JSBSim's standard atmosphere, in degrees Rankine (1.8 per K)
        f["atmosphere/delta-T"] = ic.isa_deviation_k * 1.8
        # the position first: JSBSim's initial condition keeps the velocity's frame when the
        # latitude is set, and a Mach set before it came out 3.5 % low at 34° S (0.4516 of 0.468)
        if math.isfinite(ic.latitude_rad) and math.isfinite(ic.longitude_rad):
            f["ic/lat-geod-deg"] = math.degrees(ic.latitude_rad)
            f["ic/long-gc-deg"] = math.degrees(ic.longitude_rad)
        f["ic/h-sl-ft"] = ic.altitude_m / FT_TO_M
        if math.isfinite(ic.cas_mps):
            f["ic/vc-kts"] = ic.cas_mps / KT_TO_MPS
        else:
            f["ic/mach"] = ic.mach
        f["ic/psi-true-deg"] = math.degrees(ic.heading_rad)
        f["ic/gamma-deg"] = 0.0
        f["ic/phi-deg"] = 0.0
        f["ic/beta-deg"] = 0.0
        for i in range(ENGINE_COUNT):
            f[f"fcs/throttle-cmd-norm[{i}]"] = 0.7
        f["gear/gear-cmd-norm"] = 0.0
        f.run_ic()
        f["gear/gear-cmd-norm"] = 0.0
        f["gear/gear-pos-norm"] = 0.0          # gear up (it defaults to down: ~4,000 lbf drag)
        f["propulsion/set-running"] = -1
        for _ in range(10):
            f.run()
        self.trim()

    def trim(self) -> None:
        """JSBSim's steady-level trim (simple trim), keeping the failed engines failed."""
        with _jsbsim_chatter():          # a failed trim explains itself on the C stdout
            self.fdm["simulation/do_simple_trim"] = 1
        # JSBSim's trim can clear a stopped engine's fuel cutoff (a probe: failed, stepped,
        # trimmed, the dead engine then burned its idle flow, 359 kg/h): apply it again
        for index, failed in enumerate(self.failed):
            if failed:
                self.set_engine_failed(index, True)

    # -- engines ---------------------------------------------------------------------------
    def set_engine_failed(self, index: int, failed: bool) -> None:
        if not 0 <= index < ENGINE_COUNT:
            raise ValueError(f"engine index {index} outside 0..{ENGINE_COUNT - 1}")
        f = self.fdm
        f["propulsion/active_engine"] = index
        f["propulsion/cutoff_cmd"] = 1 if failed else 0
        f[f"propulsion/engine[{index}]/seized"] = 1 if failed else 0
        if not failed:
            f["propulsion/starter_cmd"] = 1
            f[f"propulsion/engine[{index}]/set-running"] = 1
        f["propulsion/active_engine"] = -1
        self.failed[index] = failed

    # -- stepping --------------------------------------------------------------------------
    def set_controls(self, elevator: float, aileron: float, rudder: float,
                     throttle: tuple[float, ...]) -> None:
        """Normalised commands in [-1, 1] (throttle [0, 1]) — JSBSim's FCS inputs."""
        f = self.fdm
        f["fcs/elevator-cmd-norm"] = max(-1.0, min(1.0, elevator))
        f["fcs/aileron-cmd-norm"] = max(-1.0, min(1.0, aileron))
        f["fcs/rudder-cmd-norm"] = max(-1.0, min(1.0, rudder))
        for i, t in enumerate(throttle):
            f[f"fcs/throttle-cmd-norm[{i}]"] = max(0.0, min(1.0, t))

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self.fdm.run()

    _AUTOPILOT_PROPERTIES = (
        "position/h-sl-ft", "velocities/h-dot-fps", "velocities/vt-fps", "attitude/theta-rad",
        "velocities/q-rad_sec", "attitude/phi-rad", "velocities/p-rad_sec", "attitude/psi-rad",
        "velocities/r-rad_sec", "aero/beta-rad")

    def autopilot_inputs(self) -> tuple[float, ...]:
        """The few values the autopilot reads every 1/120 s, SI, without building a state:
        altitude (m, geometric), vertical speed, TAS, θ, q, φ, p, ψ, r, β."""
        if not hasattr(self, "_ap_nodes"):
            pm = self.fdm.get_property_manager()
            self._ap_nodes = [pm.get_node(n) for n in self._AUTOPILOT_PROPERTIES]
        v = [n.get_double_value() for n in self._ap_nodes]
        return (v[0] * FT_TO_M, v[1] * FT_TO_M, v[2] * FT_TO_M, v[3], v[4], v[5], v[6],
                v[7] % (2 * math.pi), v[8], v[9])

    def state(self) -> SimState:
        f = self.fdm
        p_pa = f["atmosphere/P-psf"] * PSF_TO_PA
        engines = []
        for i in range(ENGINE_COUNT):
            ff = f[f"propulsion/engine[{i}]/fuel-flow-rate-pps"] * LB_TO_KG
            n1 = f[f"propulsion/engine[{i}]/n1"] / 100.0
            running = (not self.failed[i]) and ff > 0.0 and n1 > 0.25
            engines.append(EngineReading(running, n1, ff,
                                         f[f"propulsion/engine[{i}]/thrust-lbs"] * LBF_TO_N,
                                         self.failed[i]))
        fuel_kg = sum(f[f"propulsion/tank[{i}]/contents-lbs"] for i in range(3)) * LB_TO_KG
        return SimState(
            time_s=f["simulation/sim-time-sec"],
            pressure_altitude_m=pressure_altitude_m(p_pa),
            static_pressure_pa=p_pa,
            static_temperature_k=f["atmosphere/T-R"] * RANKINE_TO_K,
            density_kgpm3=f["atmosphere/rho-slugs_ft3"] * SLUGFT3_TO_KGM3,
            true_airspeed_mps=f["velocities/vt-fps"] * FT_TO_M,
            calibrated_airspeed_mps=f["velocities/vc-kts"] * KT_TO_MPS,
            mach=f["velocities/mach"],
            angle_of_attack_rad=f["aero/alpha-rad"],
            sideslip_rad=f["aero/beta-rad"],
            roll_rad=f["attitude/phi-rad"],
            pitch_rad=f["attitude/theta-rad"],
            heading_rad=f["attitude/psi-rad"] % (2 * math.pi),
            vertical_speed_mps=f["velocities/h-dot-fps"] * FT_TO_M,
            roll_rate_radps=f["velocities/p-rad_sec"],
            pitch_rate_radps=f["velocities/q-rad_sec"],
            yaw_rate_radps=f["velocities/r-rad_sec"],
            engines=tuple(engines),
            fuel_mass_kg=fuel_kg,
            gross_mass_kg=f["inertia/weight-lbs"] * LB_TO_KG,
            rudder_rad=f["fcs/rudder-pos-rad"],
            aileron_rad=0.5 * (f["fcs/left-aileron-pos-rad"] - f["fcs/right-aileron-pos-rad"]),
            elevator_rad=f["fcs/elevator-pos-rad"],
            latitude_deg=f["position/lat-geod-deg"],
            longitude_deg=f["position/long-gc-deg"],
        )
