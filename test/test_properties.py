"""Property tests (hypothesis) of the physics, issue 3 item 5."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from oei_advisor.enums import Objective
from oei_advisor.perf.atmosphere import FT_TO_M
from oei_advisor.perf.cruise import breguet, optimum
from oei_advisor.perf.envelope import ceiling_m, speed_envelope, stall_tas_mps
from oei_advisor.perf.model import EngineOut, PerformanceModel

MODELS = {v: PerformanceModel(variant=v) for v in ("thesis", "corrected")}
variants = st.sampled_from(sorted(MODELS))
masses = st.floats(min_value=48_000.0, max_value=62_820.0)
fast = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@fast
@given(variants, st.floats(0.0, 35000.0), masses, st.floats(1000.0, 12000.0),
       st.floats(100.0, 2000.0), st.floats(0.35, 0.75))
def test_range_grows_with_fuel(v: str, ft: float, mass: float, fuel: float, extra: float,
                               mach: float) -> None:
    m = MODELS[v]
    h = ft * FT_TO_M
    r1 = breguet(m, mach, h, mass, mass - fuel)
    r2 = breguet(m, mach, h, mass + extra, mass - fuel)
    assert float(r2.range_m) > float(r1.range_m) > 0
    assert float(r2.endurance_s) > float(r1.endurance_s) > 0


@fast
@given(variants, st.floats(0.0, 40000.0), masses, st.floats(1.01, 1.5))
def test_stall_speed_scales_with_root_weight(v: str, ft: float, mass: float, k: float) -> None:
    m = MODELS[v]
    h = ft * FT_TO_M
    ratio = float(stall_tas_mps(m, h, mass * k) / stall_tas_mps(m, h, mass))
    assert math.isclose(ratio, math.sqrt(k), rel_tol=1e-9)


@fast
@given(variants, st.sampled_from([EngineOut.NONE, EngineOut.RIGHT]), st.floats(0.0, 9000.0),
       masses)
def test_speed_ordering(v: str, eo: EngineOut, ft: float, mass: float) -> None:
    """Vmin ≤ best-endurance speed ≤ best-range speed ≤ Vmax."""
    m = MODELS[v]
    h = ft * FT_TO_M
    env = speed_envelope(m, h, mass, eo)
    final = mass - 0.9 * min(14410.0, mass - 47625.0) if mass > 47625.0 else mass * 0.9
    e = optimum(m, Objective.ENDURANCE, h, mass, final, eo, envelope=env)
    r = optimum(m, Objective.RANGE, h, mass, final, eo, envelope=env)
    if not env.level_flight_possible:
        assert not r.feasible and not e.feasible
        return
    vmin = env.min_level_mach if np.isfinite(env.min_level_mach) else 0.0
    tol = 1e-6
    assert vmin - tol <= e.mach <= r.mach + tol <= env.max_level_mach + 2 * tol


@settings(max_examples=8, deadline=None)
@given(variants, st.floats(50_000.0, 60_000.0), st.floats(1500.0, 6000.0))
def test_oei_ceiling_falls_with_mass(v: str, mass: float, extra: float) -> None:
    m = MODELS[v]
    assert ceiling_m(m, mass + extra, EngineOut.RIGHT) < ceiling_m(m, mass, EngineOut.RIGHT)
