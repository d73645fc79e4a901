"""Which engine is out: the running flag, cross-checked against N1 and fuel flow.

A running engine must show fuel flow and N1 above idle-ish thresholds; a stopped engine must
show no fuel flow (its N1 may stay high for ~15 s while the fan spools down, then windmills).
Any other combination is a disagreement, reported and never guessed away: the advisor then
refuses to pick a configuration and says which engine and which signals disagree.

One exception is the shutdown itself. The FADEC drops the running flag at once, while the fuel
flow it reports lags the valve by a sample or two (JSBSim's 737 shows 0.505 kg/s on the first
stopped sample). A stopped engine whose fuel flow has not risen (beyond 1 % noise) since its
last sample, within ``FUEL_DECAY_WINDOW_S`` of the flag dropping, is "out, fuel flow
decaying": a consistent configuration, flagged as a transient so that its advice is DEGRADED
and its fuel flow does not reach the perf factor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from oei_advisor.advisor.input_checks import engines_listed
from oei_advisor.advisor.inputs import SIDE_LEFT, SIDE_RIGHT, EngineInput, EngineStateInput
from oei_advisor.perf.model import EngineOut

# A lit CFM56 idles at about 20 % N1 on the ground and much higher in flight; a windmilling fan
# turns at roughly 5-20 % N1 in cruise. Flight idle fuel flow is ≈ 0.1 kg/s.
N1_RUNNING_MIN = 0.30
FUEL_FLOW_RUNNING_MIN_KGPS = 0.03
FUEL_DECAY_WINDOW_S = 2.0
# "has not risen", to within the flow meter's noise (JSBSim's last sample before the valve
# closes reads 1e-5 kg/s above the one before it)
FUEL_DECAY_NOISE_FRACTION = 0.01
# A stopped engine's fan runs down from its N1 at the shutdown: JSBSim's CFM56 is below 30 %
# N1 13.8-15.2 s after the flag drops (the sample bags); twice that is the longest a high N1
# with no fuel flow is a spool-down. An N1 that climbs above its value at the shutdown is not
# a fan running down at all.
SPOOL_DOWN_WINDOW_S = 30.0
N1_RISE_TOLERANCE = 0.02


@dataclass(frozen=True)
class EngineMemory:
    """What the previous good sample said about one engine."""

    running: bool
    fuel_flow_kgps: float
    stopped_at_s: float          # stamp of the first sample with the flag down (NaN: running)
    n1_at_stop_fraction: float = float("nan")   # N1 on that first stopped sample


def remember(state: EngineStateInput, memory: dict[int, EngineMemory]) -> dict[int, EngineMemory]:
    """The memory after ``state`` (call for samples whose stamp was good)."""
    out: dict[int, EngineMemory] = {}
    for e in state.engines:
        prev = memory.get(e.index)
        if e.running:
            stopped, n1_at_stop = float("nan"), float("nan")
        elif prev is not None and not prev.running:
            stopped, n1_at_stop = prev.stopped_at_s, prev.n1_at_stop_fraction
        else:
            stopped, n1_at_stop = state.stamp_s, e.n1_fraction
        out[e.index] = EngineMemory(e.running, e.fuel_flow_kgps, stopped, n1_at_stop)
    return out


@dataclass(frozen=True)
class EngineAssessment:
    engine_out: EngineOut | None       # None: no consistent single configuration
    operative: tuple[bool, ...]        # per engine, as judged
    all_out: bool
    problems: tuple[str, ...]          # contradictions, in words
    notes: tuple[str, ...] = ()        # consistent but worth saying (a fan spooling down)
    transients: tuple[str, ...] = field(default=())   # a shutdown in progress (DEGRADED)


def _name(index: int, side: int) -> str:
    return f"engine {index} ({'left' if side == SIDE_LEFT else 'right'})"


def _decaying(e, stamp_s: float, memory: dict[int, EngineMemory]) -> bool:
    """A stopped engine's fuel flow that is still running down after the shutdown."""
    prev = memory.get(e.index)
    if prev is None:
        return False
    stopped_at = stamp_s if prev.running else prev.stopped_at_s
    return (math.isfinite(stopped_at) and 0.0 <= stamp_s - stopped_at <= FUEL_DECAY_WINDOW_S
            and e.fuel_flow_kgps <= prev.fuel_flow_kgps * (1 + FUEL_DECAY_NOISE_FRACTION))


def _spool_down_problem(e: EngineInput, stamp_s: float, memory: dict[int, EngineMemory]
                        ) -> str:
    """Why a stopped engine's high N1 (no fuel flow) is not a fan spooling down, or "": it has
    been high for longer than SPOOL_DOWN_WINDOW_S since the flag dropped, or it has climbed
    above its N1 at the shutdown."""
    prev = memory.get(e.index)
    if prev is None or prev.running:
        return ""                           # this sample is the shutdown's first
    since = stamp_s - prev.stopped_at_s
    if math.isfinite(since) and since > SPOOL_DOWN_WINDOW_S:
        return (f"stopped {since:.0f} s ago with no fuel flow, but N1 is still "
                f"{100 * e.n1_fraction:.0f} % (a fan runs down in about 15 s): a failed N1 "
                f"sensor or a wrong running flag")
    if math.isfinite(prev.n1_at_stop_fraction) and \
            e.n1_fraction > prev.n1_at_stop_fraction + N1_RISE_TOLERANCE:
        return (f"stopped with no fuel flow, but N1 rose from {100 * prev.n1_at_stop_fraction:.0f}"
                f" % to {100 * e.n1_fraction:.0f} %: a fan running down does not speed up")
    return ""


def _plain(e: EngineInput) -> bool | None:
    """True: running, and it shows; False: stopped, fan and fuel flow down (no note, no
    transient, no disagreement); None: anything else (the full assessment decides)."""
    n1, ff = e.n1_fraction, e.fuel_flow_kgps
    if e.running:
        if n1 >= N1_RUNNING_MIN and ff >= FUEL_FLOW_RUNNING_MIN_KGPS and \
                math.isfinite(n1) and math.isfinite(ff):
            return True
        return None
    if 0.0 <= n1 < N1_RUNNING_MIN and 0.0 <= ff < FUEL_FLOW_RUNNING_MIN_KGPS:
        return False
    return None


_PLAIN_OUT = {(True, True): EngineOut.NONE, (True, False): EngineOut.RIGHT,
              (False, True): EngineOut.LEFT}
_BOTH_SIDES = {SIDE_LEFT, SIDE_RIGHT}
_PLAIN_ASSESSMENTS: dict[tuple[bool, bool, bool], EngineAssessment] = {}


def assess_engines(state: EngineStateInput, engine_count: int = 2,
                   memory: dict[int, EngineMemory] | None = None) -> EngineAssessment:
    """Which engine is out, from one sample and (for the shutdown transient) the memory of
    the previous good one. Two engines, one each side, each plainly running or plainly
    stopped (every sample of a steady flight): decided at once, with the same answer the full
    assessment gives (``test_engine_assessment_fast_path``)."""
    engines = state.engines
    if engine_count == 2 and len(engines) == 2:
        a, b = engines
        up_a, up_b = _plain(a), _plain(b)
        if up_a is not None and up_b is not None and {a.side, b.side} == _BOTH_SIDES:
            key = (up_a, up_b, a.side == SIDE_LEFT)
            hit = _PLAIN_ASSESSMENTS.get(key)
            if hit is None:             # one of eight, made once (immutable, shared)
                left, right = (up_a, up_b) if key[2] else (up_b, up_a)
                out = _PLAIN_OUT.get((left, right))
                hit = _PLAIN_ASSESSMENTS[key] = EngineAssessment(out, (up_a, up_b),
                                                                 out is None, ())
            return hit
    return assess_engines_in_full(state, engine_count, memory)


def _judge_engine(e, stamp_s: float, memory: dict[int, EngineMemory]
                  ) -> tuple[bool, str, str]:
    """One engine: (operative, what is to be said: "" / "problem" / "note" / "transient",
    the words)."""
    if e.running and e.n1_fraction >= N1_RUNNING_MIN and \
            e.fuel_flow_kgps >= FUEL_FLOW_RUNNING_MIN_KGPS and \
            math.isfinite(e.n1_fraction) and math.isfinite(e.fuel_flow_kgps):
        return True, "", ""                     # the common case: running, and it shows
    name = _name(e.index, e.side)
    if not (math.isfinite(e.n1_fraction) and math.isfinite(e.fuel_flow_kgps)):
        return False, "problem", f"{name}: N1 or fuel flow is not a number"
    if e.n1_fraction < 0 or e.fuel_flow_kgps < 0:
        return False, "problem", f"{name}: negative N1 or fuel flow"
    n1_high = e.n1_fraction >= N1_RUNNING_MIN
    fuel_on = e.fuel_flow_kgps >= FUEL_FLOW_RUNNING_MIN_KGPS
    if e.running and fuel_on and n1_high:
        return True, "", ""
    if not e.running and not fuel_on:
        # out: N1 may still be high while the fan spools down after the shutdown
        if not n1_high:
            return False, "", ""
        spool = _spool_down_problem(e, stamp_s, memory)
        if spool:
            return False, "problem", f"{name}: {spool}"
        return False, "note", f"{name} shut down, N1 {100 * e.n1_fraction:.0f} % spooling down"
    if not e.running and _decaying(e, stamp_s, memory):
        return False, "transient", (f"{name} shut down, fuel flow {e.fuel_flow_kgps:.3f} kg/s "
                                    f"decaying")
    return e.running, "problem", (
        f"{name}: running flag says {'running' if e.running else 'not running'} but N1 is "
        f"{100 * e.n1_fraction:.0f} % and fuel flow {e.fuel_flow_kgps:.3f} kg/s")


def assess_engines_in_full(state: EngineStateInput, engine_count: int = 2,
                           memory: dict[int, EngineMemory] | None = None) -> EngineAssessment:
    """:func:`assess_engines`, every case in words."""
    memory = memory or {}
    if len(state.engines) != engine_count:
        return EngineAssessment(None, (), False, (
            f"engine_state lists {engines_listed(len(state.engines))}, the aircraft has "
            f"{engine_count}",))
    said: dict[str, list[str]] = {"problem": [], "note": [], "transient": [], "": []}
    sides = sorted(e.side for e in state.engines)
    if sides != [SIDE_LEFT, SIDE_RIGHT]:
        said["problem"].append(f"engine sides {sides} are not one left and one right")
    operative: list[bool] = []
    for e in state.engines:
        op, kind, words = _judge_engine(e, state.stamp_s, memory)
        operative.append(op)
        said[kind].append(words)
    problems, notes, transients = said["problem"], said["note"], said["transient"]
    if problems:
        return EngineAssessment(None, tuple(operative), False, tuple(problems))
    by_side = {e.side: op for e, op in zip(state.engines, operative, strict=True)}
    if by_side[SIDE_LEFT] and by_side[SIDE_RIGHT]:
        out = EngineOut.NONE
    elif by_side[SIDE_LEFT]:
        out = EngineOut.RIGHT
    elif by_side[SIDE_RIGHT]:
        out = EngineOut.LEFT
    else:
        return EngineAssessment(None, tuple(operative), True, (), tuple(notes),
                                tuple(transients))
    return EngineAssessment(out, tuple(operative), False, (), tuple(notes), tuple(transients))
