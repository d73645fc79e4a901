"""Smoothness is part of correctness (issue 11): the best speeds are continuous in altitude.

The sweep is the issue's: 38 altitudes (0-37,000 ft, every 1,000 ft) x 11 masses (42-62.8 t)
x 3 engine states = 1,254 points, with the default fuel. At each mass and engine state the
best-range and best-endurance Mach numbers, from sea level to the ceiling, must

* never run backwards: the Mach never falls as the altitude rises (beyond 1e-4), and
* never step: a step is the change from one level to the next beyond the trend of its
  neighbours, |s_i - (s_(i-1) + s_(i+1))/2| with s_i the relative Mach change per 1,000 ft,
  at most 1 %.

Why not the raw change per 1,000 ft: a best speed held at constant CAS rises in Mach by about
1.7 % per 1,000 ft from the atmosphere alone (at constant Mach its CAS falls as fast), so a raw
1 % bound fails on a perfectly smooth profile. What the bilinear tables did was different: the
speed jumped and came back (3-6 % against its neighbours), and ran backwards.

Both rules apply where the optimum is free. An optimum held on an envelope bound follows the
bound: near the one-engine ceiling the thrust-limited Vmax falls, and so must the best-range
speed pressed against it (it is flagged ``bound_limited == "high"``).

On the pre-issue-11 core (bilinear tables) this sweep finds 105 best-range reversals and 273
steps above 1 %.
"""

from __future__ import annotations

import numpy as np
import pytest

from oei_advisor.perf.atmosphere import FT_TO_M
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.point import analyse_point

ALTITUDES_FT = np.arange(38) * 1000.0
MASSES_KG = np.linspace(42_000.0, 62_820.0, 11)
MAX_STEP = 0.01          # the issue's 1 % per 1,000 ft
REVERSAL_TOL = 1e-4


@pytest.fixture(scope="module")
def sweep() -> dict:
    model = PerformanceModel()
    out: dict = {}
    for eo in (EngineOut.NONE, EngineOut.RIGHT, EngineOut.LEFT):
        for mass in MASSES_KG:
            prof = {"range": ([], []), "endurance": ([], [])}
            for ft in ALTITUDES_FT:
                p = analyse_point(model, ft * FT_TO_M, float(mass), eo)
                for name, opt in (("range", p.best_range), ("endurance", p.best_endurance)):
                    ok = p.drift_down.holdable and opt.feasible
                    prof[name][0].append(opt.mach if ok else np.nan)
                    prof[name][1].append(ok and opt.bound_limited == "")
            for name, (mach, free) in prof.items():
                out[(eo, float(mass), name)] = (np.array(mach), np.array(free))
    return out


def test_the_sweep_is_the_issues(sweep: dict) -> None:
    assert len(ALTITUDES_FT) * len(MASSES_KG) * 3 == 1254
    steps = sum(int(np.isfinite(np.diff(m)).sum()) for (_, _, n), (m, _) in sweep.items()
                if n == "range")
    assert steps > 800            # the issue counted 849 neighbouring steps below the ceilings


@pytest.mark.parametrize("objective", ["range", "endurance"])
def test_best_speeds_never_run_backwards(sweep: dict, objective: str) -> None:
    bad = []
    for (eo, mass, name), (mach, free) in sweep.items():
        if name != objective:
            continue
        rel = np.diff(mach) / mach[:-1]
        both_free = free[:-1] & free[1:]
        for i in np.flatnonzero(both_free & (rel < -REVERSAL_TOL)):
            bad.append((eo.value, mass, ALTITUDES_FT[i], mach[i], mach[i + 1]))
    assert not bad, bad[:5]


@pytest.mark.parametrize("objective", ["range", "endurance"])
def test_best_speeds_have_no_step_above_one_percent_per_1000_ft(sweep: dict,
                                                                objective: str) -> None:
    bad = []
    worst = 0.0
    for (eo, mass, name), (mach, free) in sweep.items():
        if name != objective:
            continue
        s = np.diff(mach) / mach[:-1]
        f = free[:-1] & free[1:]
        dev = np.abs(s[1:-1] - 0.5 * (s[:-2] + s[2:]))
        ok = f[1:-1] & f[:-2] & f[2:]
        if ok.any():
            worst = max(worst, float(np.nanmax(np.where(ok, dev, 0.0))))
        for i in np.flatnonzero(ok & (dev > MAX_STEP)):
            bad.append((eo.value, mass, ALTITUDES_FT[i + 1], float(dev[i])))
    assert not bad, (len(bad), bad[:5])
    assert worst < MAX_STEP


def test_bound_limited_optima_sit_on_their_bound(sweep: dict) -> None:
    """Where the rules above do not apply, the optimum is on the envelope: its Mach is within
    the 0.002 tolerance of the usable range's end (checked at one such point, recomputed)."""
    from oei_advisor.perf.cruise import usable_speed_range
    model = PerformanceModel()
    for (eo, mass, name), (mach, free) in sweep.items():
        if name != "range" or eo is EngineOut.NONE:
            continue
        held = np.flatnonzero(np.isfinite(mach) & ~free)
        if held.size:
            ft = ALTITUDES_FT[held[-1]]
            p = analyse_point(model, ft * FT_TO_M, mass, eo)
            lo, hi = usable_speed_range(p.envelope, model)
            assert min(abs(p.best_range.mach - lo), abs(p.best_range.mach - hi)) < 2e-3
            return
    pytest.fail("no bound-limited optimum in the sweep")
