"""The attack campaign (tools/attack_advisor.py) briefly, against one live managed node over
loopback DDS: a service storm (60 what-if requests, 40 at once then 16 in flight, three with
10^6 engine entries), a raw-bytes flood (300 payloads that are not samples) and a lifecycle
storm (250 transitions by id and label from whatever state, as `make bench`: the node's two
warnings per refusal once filled the tool's unread stderr pipe, and the node hung in write(2)
mid-storm). `make bench` runs the storms at full size.

Before the what-if work had a thread of its own, one patrol plan at a new altitude held the
live advice for 0.12-1.0 s and a storm left gaps of 2.9 s; an invalid transition killed the
managed node (rclpy #1209). Expected values are the issue's bounds: no gap over 0.5 s, every
live advisory VALID, every oversized request refused, no VALID on garbage, every lifecycle
answer the one the lifecycle's state machine (design.ros2.org node_lifecycle) gives."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.dds


@pytest.fixture(scope="module")
def campaign() -> dict:
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "attack_advisor.py"), "--json",
                           "--requests", "60", "--garbage", "300", "--transitions", "250",
                           "--hang-s", "90"],
                          capture_output=True, text=True, timeout=400)
    out = proc.stdout
    assert "{" in out, out[-2000:] + proc.stderr[-2000:]
    report = json.loads(out[:out.rindex("}") + 1])
    report["_exit"] = proc.returncode
    return report


def test_the_live_advice_keeps_its_period_through_a_service_storm(campaign) -> None:
    storm = campaign["service_storm"]
    assert storm["unanswered"] == 0 and storm["answered"] == 60, storm
    assert storm["oversized_refused"] == storm["oversized"] == 3, storm
    assert storm["plans_valid"] >= 25, storm
    assert storm["live_advisories"] >= 10, storm
    assert storm["max_gap_s"] <= 0.5, storm
    assert storm["live_not_valid"] == 0, storm["live_not_valid_examples"]
    assert storm["verdict"] == "PASS"


def test_garbage_on_the_inputs_is_never_used(campaign) -> None:
    flood = campaign["raw_flood"]
    assert flood["garbage"] >= 300 and flood["node_alive"], flood
    assert flood["valid_on_garbage"] == 0 and flood["valid_after_flood"], flood
    assert flood["verdict"] == "PASS"


def test_every_lifecycle_answer_is_the_state_machines(campaign) -> None:
    life = campaign["lifecycle_storm"]
    assert life["transitions"] >= 250 and life["node_alive"], life
    assert life["accepted"] > 0 and life["refused"] > 0, life
    assert life["disagreements"] == 0, life["disagreement_examples"]
    assert campaign["valid_at_the_end"] and campaign["node_exit_code"] == 0, \
        campaign["node_stderr_tail"]
    assert campaign["verdict"] == "PASS" and campaign["_exit"] == 0


@pytest.mark.parametrize("phase,judge,fault", [
    ("service_storm", "storm_verdict", {"max_gap_s": 0.6}),
    ("service_storm", "storm_verdict", {"live_not_valid": 1}),
    ("service_storm", "storm_verdict", {"unanswered": 1}),
    ("service_storm", "storm_verdict", {"oversized_refused": 1}),
    ("raw_flood", "flood_verdict", {"valid_on_garbage": 1}),
    ("raw_flood", "flood_verdict", {"node_alive": False}),
    ("raw_flood", "flood_verdict", {"valid_after_flood": False}),
    ("lifecycle_storm", "lifecycle_verdict", {"disagreements": 1}),
    ("lifecycle_storm", "lifecycle_verdict", {"node_alive": False}),
    ("lifecycle_storm", "lifecycle_verdict", {"accepted": 0}),
])
def test_each_verdict_turns_red_on_a_planted_fault(campaign, phase, judge, fault) -> None:
    """The campaign's own figures with one fault planted: the phase's verdict is FAIL."""
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import attack_advisor
    finally:
        sys.path.pop(0)
    figures = copy.deepcopy(campaign[phase])
    assert getattr(attack_advisor, judge)(figures) == "PASS"
    figures.update(fault)
    assert getattr(attack_advisor, judge)(figures) == "FAIL"


def test_a_campaign_stopped_by_an_error_still_reports_and_fails(monkeypatch) -> None:
    """A request the node never answers ends the campaign: the figures so far, the error and
    the node's state in the report, the verdict FAIL (it was a traceback and no report: `make
    bench attack` then failed on the missing JSON, saying nothing of the node). Planted: the
    first step raises as an unanswered service call does."""
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import attack_advisor
    finally:
        sys.path.pop(0)

    def unanswered(c) -> None:
        # once the node is up (a node still starting ignores the SIGINT that ends it, as
        # a child of an xdist worker: SIGINT ignored is inherited), then as a call unanswered
        assert c.spin_until(c.get.service_is_ready, 60.0)
        raise RuntimeError("/oei_advisor/change_state did not answer in 30 s")

    monkeypatch.setattr(attack_advisor, "bring_to_active", unanswered)
    r = attack_advisor.run(requests=1, garbage=1, transitions=1, seed=1, hang_s=5.0)
    assert r["error"] == "/oei_advisor/change_state did not answer in 30 s"
    assert r["node_alive_at_the_error"] is True and r["verdict"] == "FAIL"
    assert "service_storm" not in r and isinstance(r["node_stderr_tail"], str)
