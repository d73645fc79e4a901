"""The engine checks' fast paths (the steady-flight samples, decided without building words)
give exactly the full assessment's answers: random engine states, edge values included."""

from __future__ import annotations

import math
import random

from oei_advisor.advisor.engine_out import (
    EngineMemory,
    assess_engines,
    assess_engines_in_full,
)
from oei_advisor.advisor.input_checks import check_engines, check_engines_in_full
from oei_advisor.advisor.inputs import EngineInput, EngineStateInput
from oei_advisor.aircraft.loader import load_aircraft

EDGES_N1 = (0.0, -0.0, 0.05, 0.2999, 0.3, 0.85, 1.0, 1.05, 1.2, 5.0, -0.1, math.nan, math.inf)
EDGES_FF = (0.0, 0.01, 0.0299, 0.03, 0.7, 1.5, 3.0, -0.01, math.nan, math.inf)
EDGES_THRUST = (math.nan, 0.0, 20000.0, -1.0, 1e6, math.inf)


def _random_state(rng: random.Random) -> EngineStateInput:
    engines = []
    for k in range(rng.choice((2, 2, 2, 2, 1, 3, 0))):
        index = rng.choice((k, k, k, 0, 1, 2, -1, 255))
        side = rng.choice((k, k, k, 0, 1, 2))
        running = rng.random() < 0.6
        if rng.random() < 0.5:          # a plain sample, running or stopped
            n1, ff = (0.85, 0.7) if running else (rng.choice((0.0, 0.1)), 0.0)
        else:
            n1, ff = rng.choice(EDGES_N1), rng.choice(EDGES_FF)
        engines.append(EngineInput(index, side, running, n1, ff, rng.choice(EDGES_THRUST),
                                   rng.random() < 0.5))
    return EngineStateInput(rng.uniform(0, 100), tuple(engines), 9000.0, 60000.0)


def test_engine_assessment_fast_path() -> None:
    rng = random.Random(17)
    plain = 0
    for _ in range(20000):
        state = _random_state(rng)
        memory = {} if rng.random() < 0.5 else {
            0: EngineMemory(rng.random() < 0.5, 0.6, rng.choice((math.nan, state.stamp_s - 1))),
            1: EngineMemory(rng.random() < 0.5, 0.6, rng.choice((math.nan, state.stamp_s - 1)))}
        fast = assess_engines(state, 2, memory)
        full = assess_engines_in_full(state, 2, memory)
        assert fast == full, (state, fast, full)
        plain += not (full.problems or full.notes or full.transients)
    assert plain > 1000        # the cases the fast path decides were drawn, often


def test_engine_checks_fast_path() -> None:
    aircraft = load_aircraft()
    rng = random.Random(23)
    passed = 0
    for _ in range(20000):
        state = _random_state(rng)
        fast, full = check_engines(state, aircraft), check_engines_in_full(state, aircraft)
        assert fast == full, (state, fast, full)
        passed += not full
    assert passed > 200        # samples that keep every bound were drawn
