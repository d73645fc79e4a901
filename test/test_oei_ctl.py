"""oei-ctl, the ros2 CLI verbs from the venv, against a live managed advisor node over
loopback DDS: lifecycle get/set, topic echo/hz, service call evaluate/plan_patrol, param
get/set. Expected answers come from the lifecycle's state machine (design.ros2.org
node_lifecycle), the node's declared parameters and the services' documented refusals."""

from __future__ import annotations

import subprocess

import pytest
import yaml
from ros_harness import VENV_BIN, start_process, stop_process

pytestmark = pytest.mark.dds


def ctl(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(VENV_BIN / "oei-ctl"), "--timeout", "30", *args],
                          capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def managed():
    proc = start_process("oei-advisor-node", "--lifecycle", "-p", "advisory_rate_hz:=5.0")
    try:
        yield proc
    finally:
        assert stop_process(proc) == 0


def test_lifecycle_get_and_set(managed) -> None:
    got = ctl("lifecycle", "get", "oei_advisor")
    assert got.returncode == 0 and got.stdout.strip() == "unconfigured [1]", got
    refused = ctl("lifecycle", "set", "oei_advisor", "activate")      # not from unconfigured
    assert refused.returncode == 1 and "refused" in refused.stdout, refused
    for transition, state in (("configure", "inactive [2]"), ("activate", "active [3]")):
        assert ctl("lifecycle", "set", "oei_advisor", transition).returncode == 0
        assert ctl("lifecycle", "get", "oei_advisor").stdout.strip() == state
    assert managed.poll() is None


def test_topic_echo_and_hz(managed) -> None:
    echo = ctl("topic", "echo", "/advisor/speed", "--count", "1")
    assert echo.returncode == 0, echo.stderr
    msg = yaml.safe_load(echo.stdout.split("---", 1)[1])
    assert msg["header"]["frame_id"] == "base_link" and "status" in msg
    hz = ctl("topic", "hz", "/advisor/speed", "--count", "6")
    assert hz.returncode == 0 and "average rate:" in hz.stdout and "window: 6" in hz.stdout, hz
    assert float(hz.stdout.split("average rate:")[1].split()[0]) > 0
    missing = ctl("--timeout", "2", "topic", "echo", "/no/such/topic")
    assert missing.returncode == 2 and "no publisher of /no/such/topic" in missing.stderr


def test_service_calls(managed) -> None:
    evaluate = ctl("service", "call", "evaluate", "--pressure-altitude-m", "3048",
                   "--gross-mass-kg", "60000", "--fuel-mass-kg", "9000",
                   "--engine-operative", "true,false", "--objective", "range")
    assert evaluate.returncode == 0, evaluate.stdout + evaluate.stderr
    speed = yaml.safe_load(evaluate.stdout)["speed"]
    # the README's band for one engine out at 10,000 ft (corrected model): M 0.44-0.53
    assert speed["status"]["validity"] in (0, 1)
    assert 0.40 < speed["best_range_mach"] < 0.55
    bad = ctl("service", "call", "evaluate", "--objective", "7")
    assert bad.returncode == 2 and "objective 7: expected range (0) or endurance (1)" in \
        bad.stderr
    patrol = ctl("service", "call", "plan_patrol", "--gross-mass-kg", "60000",
                 "--fuel-mass-kg", "20000", "--reserve-fuel-kg", "1441",
                 "--cruise-pressure-altitude-m", "7620", "--station-pressure-altitude-m",
                 "3048", "--distance-to-station-m", "300000",
                 "--distance-station-to-base-m", "250000")
    answer = yaml.safe_load(patrol.stdout)
    # 20,000 kg is more than the tanks hold (14,410 kg): INVALID, exit 1
    assert patrol.returncode == 1 and answer["status"]["validity"] == 2
    assert "tank capacity" in answer["status"]["reason"]


def test_param_get_and_set(managed) -> None:
    assert ctl("param", "get", "oei_advisor", "objective").stdout.strip() == "endurance"
    ok = ctl("param", "set", "oei_advisor", "objective", "range")
    assert ok.returncode == 0 and "successful" in ok.stdout
    assert ctl("param", "get", "oei_advisor", "objective").stdout.strip() == "range"
    bad = ctl("param", "set", "oei_advisor", "objective", "sideways")
    assert bad.returncode == 1 and "must be one of" in bad.stdout
    assert ctl("param", "get", "oei_advisor", "objective").stdout.strip() == "range"
    rate = ctl("param", "set", "oei_advisor", "advisory_rate_hz", "500.0")   # range 0.1-50
    assert rate.returncode == 1 and "failed" in rate.stdout
    none = ctl("param", "get", "oei_advisor", "no_such_parameter")
    assert none.returncode == 1 and "no parameter" in none.stderr
