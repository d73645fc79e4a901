"""Issue 5: the sim bridge as a ROS 2 process, over real DDS, in accelerated time."""

from __future__ import annotations

import itertools
import subprocess
from pathlib import Path

import pytest
from oei_advisor_msgs.msg import AirData, ControlSurfaces, EngineState
from oei_advisor_msgs.srv import SetEngineFailure
from ros_harness import SENSOR, VENV_BIN, Harness, start_process, stop_process
from rosgraph_msgs.msg import Clock
from test_sim_flight import _listening_sockets

from oei_advisor.ros.conversions import stamp_to_s

pytestmark = pytest.mark.dds


def test_failure_service_clock_and_no_sockets() -> None:
    proc = start_process("oei-sim-bridge", "-p", "real_time_factor:=10.0",
                         "-p", "duration_s:=120.0")
    h = Harness()
    engines: list[EngineState] = []
    air: list[AirData] = []
    clock: list[Clock] = []
    ctl: list[ControlSurfaces] = []
    h.node.create_subscription(EngineState, "engine_state", engines.append, SENSOR)
    h.node.create_subscription(AirData, "air_data", air.append, SENSOR)
    h.node.create_subscription(Clock, "/clock", clock.append, 10)
    h.node.create_subscription(ControlSurfaces, "sim/control_surfaces", ctl.append, SENSOR)
    client = h.node.create_client(SetEngineFailure, "sim/set_engine_failure")
    try:
        assert h.spin_until(lambda: len(engines) > 20 and len(clock) > 20 and ctl, 30.0)
        assert all(e.running for e in engines[-1].engines)
        a = air[-1]
        assert a.pressure_altitude_m == pytest.approx(3048.0, abs=60.0)
        assert a.mach == pytest.approx(0.45, abs=0.01)
        assert 0.0 <= a.heading_rad < 6.2832
        # 50 Hz in sim time on JSBSim's 120 Hz steps: intervals of 2 or 3 steps, 20 ms on
        # average. The subscription is best effort, so on a loaded machine a sample may be
        # lost (a longer interval): the rate is judged over ten intervals in a row with none
        # lost (the mean of the last ten, whatever they held, was a wall-clock bound in
        # disguise)
        dt = [stamp_to_s(b.header.stamp) - stamp_to_s(a.header.stamp)
              for a, b in itertools.pairwise(engines)]
        assert all(x > 0 and abs(x * 120 - round(x * 120)) < 1e-3 for x in dt), dt[:20]
        runs = [dt[i:i + 10] for i in range(len(dt) - 9)
                if all(round(x * 120) <= 3 for x in dt[i:i + 10])]
        assert runs, dt
        assert sum(runs[-1]) / 10 == pytest.approx(0.02, abs=0.002)
        assert client.wait_for_service(timeout_sec=10.0)
        t_request = stamp_to_s(clock[-1].clock)
        future = client.call_async(SetEngineFailure.Request(engine_index=1, failed=True))
        assert h.spin_until(future.done, 10.0) and future.result().success
        assert h.spin_until(lambda: not engines[-1].engines[1].running, 10.0)
        k = next(i for i, e in enumerate(engines) if not e.engines[1].running)
        first_down = engines[k]
        # after the request, and from then on for good (how soon in sim time depends on how
        # soon the loaded bridge serves the call: the spin's 10 s wall bound is the hang bound)
        assert stamp_to_s(first_down.header.stamp) >= t_request
        assert h.spin_until(lambda: len(engines) > k + 20, 10.0)
        assert not any(e.engines[1].running for e in engines[k:])
        assert first_down.engines[1].fuel_flow_kgps == 0.0
        assert first_down.engines[1].windmilling
        bad = client.call_async(SetEngineFailure.Request(engine_index=7, failed=True))
        assert h.spin_until(bad.done, 10.0) and not bad.result().success
        assert "engine index 7" in bad.result().message
        assert _listening_sockets(proc.pid) == []
    finally:
        h.close()
        assert stop_process(proc) == 0


def test_scenario_plays_to_the_end_and_exits(tmp_path: Path) -> None:
    scenario = tmp_path / "short.yaml"
    scenario.write_text(
        "name: short\n"
        "initial: {altitude_ft: 8000, mach: 0.42, heading_deg: 180, gross_mass_kg: 55000,"
        " fuel_mass_kg: 8000}\n"
        "events:\n  - {t_s: 5, fail_engine: left}\n"
        "  - {t_s: 10, turn: {heading_change_deg: 90, bank_deg: 20}}\n"
        "  - {t_s: 60, end: true}\n")
    out = subprocess.run([str(VENV_BIN / "oei-sim-bridge"), "--scenario", str(scenario),
                          "--ros-args", "-p", "real_time_factor:=0.0"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "scenario: t=5 s fail_engine 0" in out.stderr + out.stdout
    assert "scenario: t=60 s end" in out.stderr + out.stdout


def test_bad_scenario_is_a_clear_error(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nevents:\n  - {t_s: 5, explode: true}\n")
    out = subprocess.run([str(VENV_BIN / "oei-sim-bridge"), "--scenario", str(bad)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert "exactly one of" in out.stderr


def test_clock_published_at_real_time_too() -> None:
    """Issue 10: the bridge published /clock only when rtf != 1, so sim_demo.launch.py at its
    default rtf:=1.0 left its use_sim_time advisor with no clock at all."""
    proc = start_process("oei-sim-bridge", "-p", "real_time_factor:=1.0",
                         "-p", "duration_s:=30.0")
    h = Harness()
    clock: list[Clock] = []
    engines: list[EngineState] = []
    h.node.create_subscription(Clock, "/clock", clock.append, 10)
    h.node.create_subscription(EngineState, "engine_state", engines.append, SENSOR)
    try:
        assert h.spin_until(lambda: len(clock) > 10 and len(engines) > 10, 30.0)
        ticks = [stamp_to_s(c.clock) for c in clock]
        assert all(b >= a for a, b in itertools.pairwise(ticks))
        # the clock and the inputs share one time base
        assert abs(stamp_to_s(engines[-1].header.stamp) - ticks[-1]) < 1.0
    finally:
        h.close()
        stop_process(proc)
