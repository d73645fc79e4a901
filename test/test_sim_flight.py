"""Issue 5: the JSBSim 737 flown by our autopilot (no ROS): failure, turns, no sockets."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.sim.flight import SimulatedFlight
from oei_advisor.sim.jsbsim_model import InitialConditions

FT = 0.3048
KT = 1852.0 / 3600.0
HELPER = Path(__file__).parent / "helpers" / "socket_probe.py"


def fly(flight: SimulatedFlight, seconds: float, every_s: float = 0.5):
    """Fly and sample the full state every ``every_s``."""
    out = []
    end = flight.time_s + seconds
    n = round(every_s / flight.dt_s)
    i = 0
    while flight.time_s < end:
        flight.step()
        i += 1
        if i % n == 0:
            out.append(flight.sim.state())
    return out


@pytest.fixture(scope="module")
def failure_run():
    """10,000 ft, M 0.45, 60 t: the right engine fails at t = 20 s; 240 s flown after it."""
    flight = SimulatedFlight(InitialConditions(altitude_m=10000 * FT, mach=0.45,
                                               gross_mass_kg=60000.0, fuel_mass_kg=10000.0))
    h0, v0 = flight.targets.altitude_m, flight.targets.tas_mps
    before = fly(flight, 20.0)
    t_fail = flight.time_s
    flight.fail_engine(1)
    quick = fly(flight, 0.5, every_s=1 / 120)
    after = fly(flight, 240.0)
    return flight, h0, v0, t_fail, before, quick, after


def test_engine_reported_down_within_half_a_second(failure_run) -> None:
    _, _, _, t_fail, _, quick, _ = failure_run
    down = [s for s in quick if not s.engines[1].running]
    assert down and down[0].time_s - t_fail <= 0.5
    last = quick[-1].engines[1]
    assert last.fuel_flow_kgps == 0.0
    assert quick[-1].engines[0].running


def test_failed_engine_windmills_and_burns_nothing(failure_run) -> None:
    *_, after = failure_run
    e = after[-1].engines[1]
    assert not e.running and e.fuel_flow_kgps == 0.0
    assert 0.0 < e.n1_fraction < 0.3          # fan turning in the airflow, not lit


def test_altitude_sideslip_and_speed_after_failure(failure_run) -> None:
    _, h0, v0, t_fail, _, _, after = failure_run
    alt_dev_ft = max(abs(s.pressure_altitude_m - h0) for s in after) / FT
    assert alt_dev_ft <= 150.0                                         # ±150 ft
    settled = [s for s in after if s.time_s > t_fail + 60.0]
    assert max(abs(math.degrees(s.sideslip_rad)) for s in settled) <= 1.0      # ±1°
    tail = [s for s in after if s.time_s > t_fail + 180.0]
    assert max(abs(s.true_airspeed_mps - v0) for s in tail) / KT <= 5.0        # ±5 kt
    print(f"\nfailure at 10 kft M0.45: max altitude deviation {alt_dev_ft:.0f} ft, max settled "
          f"sideslip {max(abs(math.degrees(s.sideslip_rad)) for s in settled):.2f}°")


def test_autopilot_trim_against_advisor_trim(failure_run) -> None:
    """Compare what JSBSim needed with what the model advises (same sign; magnitudes
    reported): rudder, aileron, bank, and the fuel flow (whose ratio the perf factor learns)."""
    *_, after = failure_run
    tail = after[-40:]
    mean = lambda f: sum(f(s) for s in tail) / len(tail)  # noqa: E731
    rudder, aileron = mean(lambda s: s.rudder_rad), mean(lambda s: s.aileron_rad)
    bank, ff = mean(lambda s: s.roll_rad), mean(lambda s: s.engines[0].fuel_flow_kgps)
    mach, alt = mean(lambda s: s.mach), mean(lambda s: s.pressure_altitude_m)
    mass = mean(lambda s: s.gross_mass_kg)
    model = PerformanceModel()
    lf = model.level_flight(mach, alt, mass, EngineOut.RIGHT, zero_sideslip=True)
    assert rudder > 0 and float(lf.rudder_rad) > 0        # both: left rudder (toward live)
    ratio = ff / float(lf.fuel_flow_kgps)
    print(f"\nJSBSim vs advisor model, right engine out, M{mach:.3f}, {alt / FT:.0f} ft: rudder "
          f"{math.degrees(rudder):+.2f}° vs {math.degrees(float(lf.rudder_rad)):+.2f}°, aileron "
          f"{math.degrees(aileron):+.2f}° vs {math.degrees(float(lf.aileron_rad)):+.2f}°, bank "
          f"{math.degrees(bank):+.2f}° vs {math.degrees(float(lf.bank_rad)):+.2f}°, fuel flow "
          f"{ff:.3f} vs {float(lf.fuel_flow_kgps):.3f} kg/s (x{ratio:.2f})")
    # the calibrated 737-300 (issue 13), flown by the autopilot rather than trimmed: its fuel
    # flow within 3 % of the model's (the stock 737 burned 34-46 % more), the trim within the
    # issue's bounds (rudder ±25 %, aileron ±50 % or ±0.5°, bank ±0.5°)
    assert ratio == pytest.approx(1.0, abs=0.03)
    assert float(lf.rudder_rad) == pytest.approx(rudder, rel=0.25)
    assert abs(float(lf.aileron_rad) - aileron) <= max(0.5 * abs(aileron), math.radians(0.5))
    assert abs(float(lf.bank_rad) - bank) <= math.radians(0.5)


@pytest.mark.parametrize("change_deg", [-180.0, 180.0])
def test_turns_complete(change_deg: float) -> None:
    flight = SimulatedFlight(InitialConditions(altitude_m=10000 * FT, mach=0.45,
                                               gross_mass_kg=60000.0, fuel_mass_kg=10000.0))
    flight.fail_engine(1)
    fly(flight, 30.0)
    start = flight.sim.state().heading_rad
    h0 = flight.targets.altitude_m
    flight.start_turn(math.radians(change_deg), math.radians(20.0))
    # 140 s at 20° bank, 148 m/s: the turn toward the live engine is slower (the rudder's side
    # force, at zero sideslip, opposes the turn), so it rolls out later
    states = fly(flight, 180.0)
    assert not flight.turning
    banks = [math.degrees(s.roll_rad) for s in states[:60]]
    assert max(abs(b) for b in banks) == pytest.approx(20.0, abs=3.0)
    assert (min(banks) < -15) if change_deg < 0 else (max(banks) > 15)
    final = states[-1].heading_rad
    turned = math.degrees((final - start + math.pi) % (2 * math.pi) - math.pi)
    assert abs(abs(turned) - 180.0) <= 3.0
    assert max(abs(s.pressure_altitude_m - h0) for s in states) / FT <= 150.0


def _listening_sockets(pid: int) -> list[str]:
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            cols = line.split()
            if cols[3] == "0A" and cols[9] in inodes:          # 0A = LISTEN
                found.append(f"{table}:{cols[1]}")
    return found


def _probe(what: str) -> list[str]:
    proc = subprocess.Popen([sys.executable, str(HELPER), what], stdout=subprocess.PIPE,
                            text=True)
    try:
        for line in proc.stdout:
            if line.strip() == "ready":
                break
        return _listening_sockets(proc.pid)
    finally:
        proc.kill()
        proc.wait()


def test_jsbsim_opens_no_listening_socket() -> None:
    assert _probe("listen"), "negative control: the probe must see a listener when one exists"
    assert _probe("jsbsim") == []
