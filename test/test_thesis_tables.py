"""The `thesis` variant against the thesis's own tables (issue 3, item 5).

Each check names its table; the thesis value and the tolerance stand in the test.
"""

from __future__ import annotations

import numpy as np
import pytest

from oei_advisor.enums import Objective
from oei_advisor.perf.atmosphere import FT_TO_M, NM_TO_M
from oei_advisor.perf.cruise import breguet, optimum, step_integration
from oei_advisor.perf.envelope import ceiling_m, speed_envelope
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.turning import sustained_turn

MTOW = 62820.0
FINAL = MTOW - 0.9 * 14410.0      # §4.9.1: 14,410 kg of fuel, 10 % reserve
HOUR = 3600.0
EPS = 1e-6     # tolerances are inclusive: 0.80 - 0.74 must count as "within 0.06"


@pytest.fixture(scope="module")
def thesis() -> PerformanceModel:
    return PerformanceModel(variant="thesis")


# Table 11: altitude ft -> (Vmin Mach, Vmax Mach) AEO at MTOW; Vmax 0.80 is the sweep cap
TABLE11 = {0: (0.13, 0.78), 5000: (0.16, 0.79), 10000: (0.19, 0.80), 20000: (0.27, 0.80),
           30000: (0.43, 0.80), 35000: (0.69, 0.80)}


@pytest.mark.parametrize("ft", TABLE11)
def test_table11_vmin_vmax(thesis: PerformanceModel, ft: int) -> None:
    vmin, vmax = TABLE11[ft]
    tol = 0.03 if ft == 35000 else 0.01            # issue 3: ±0.01 Mach, ±0.03 at 35 kft
    env = speed_envelope(thesis, ft * FT_TO_M, MTOW, EngineOut.NONE)
    assert env.min_level_mach == pytest.approx(vmin, abs=tol + EPS)
    if vmax < 0.80:                                 # only below the 0.80 sweep cap
        assert env.max_level_mach == pytest.approx(vmax, abs=tol + EPS)
    else:
        assert env.max_level_mach >= 0.80 - tol


# Table 12: ft -> (best range nm, best endurance h, best-range Mach, best-endurance Mach)
TABLE12 = {0: (1288, 5.0, 0.45, 0.34), 5000: (1395, 5.01, 0.51, 0.36),
           10000: (1527, 5.06, 0.56, 0.41), 20000: (1894, 5.34, 0.67, 0.51),
           30000: (2372, 5.88, 0.74, 0.61), 35000: (2562, 5.99, 0.78, 0.69)}


@pytest.mark.parametrize("ft", TABLE12)
def test_table12_aeo_optima(thesis: PerformanceModel, ft: int) -> None:
    rng, end, m_r, m_e = TABLE12[ft]
    low = ft <= 10000
    h = ft * FT_TO_M
    r = optimum(thesis, Objective.RANGE, h, MTOW, FINAL)
    e = optimum(thesis, Objective.ENDURANCE, h, MTOW, FINAL)
    assert r.range_m / NM_TO_M == pytest.approx(rng, rel=0.03)                 # ±3 %
    assert e.endurance_s / HOUR == pytest.approx(end, rel=0.02 if low else 0.09)
    assert r.mach == pytest.approx(m_r, abs=(0.02 if low else 0.06) + EPS)
    assert e.mach == pytest.approx(m_e, abs=(0.02 if low else 0.06) + EPS)


def test_tables17_18_step_integration_converges_to_closed_form(thesis: PerformanceModel) -> None:
    # Tables 17/18 (AEO 10 kft): the weight-step sums converge on Breguet (1527.4 vs 1527 nm).
    # Ours: 50 steps within 0.5 % of Eq. 17/18 at the best-range and best-endurance Mach.
    h = 10000 * FT_TO_M
    for objective in Objective:
        opt = optimum(thesis, objective, h, MTOW, FINAL)
        closed = breguet(thesis, opt.mach, h, MTOW, FINAL)
        steps = step_integration(thesis, opt.mach, h, MTOW, FINAL, steps=50)
        assert float(steps.range_m) == pytest.approx(float(closed.range_m), rel=0.005)
        assert float(steps.endurance_s) == pytest.approx(float(closed.endurance_s), rel=0.005)
    # and 1 step is already close but not identical (the thesis: 1525 vs 1527.4 nm)
    one = step_integration(thesis, 0.56, h, MTOW, FINAL, steps=1)
    fifty = step_integration(thesis, 0.56, h, MTOW, FINAL, steps=50)
    assert float(one.range_m) != float(fifty.range_m)
    assert float(one.range_m) == pytest.approx(float(fifty.range_m), rel=0.01)
    # Table 17's 50-step figure itself: 1527.4 nm, ±3 %
    assert float(fifty.range_m) / NM_TO_M == pytest.approx(1527.4, rel=0.03)


# Table 13: Vmca (Mach) with OEI from Eq. 26 at 15° rudder, thrust at M 0.2
TABLE13 = {0: 0.196, 2000: 0.199, 4000: 0.20, 5000: 0.21, 8000: 0.21, 10000: 0.22}


@pytest.mark.parametrize("ft", TABLE13)
def test_table13_vmca(thesis: PerformanceModel, ft: int) -> None:
    # ±10 %: matched with the thesis's engine arm of ≈ 9.0 m (see the YAML); with the real
    # 4.9 m arm Eq. 26 gives 0.74x these values
    env = speed_envelope(thesis, ft * FT_TO_M, MTOW, EngineOut.RIGHT)
    assert env.vmca_mach == pytest.approx(TABLE13[ft], rel=0.10)


def test_table14_15_oei_what_matches(thesis: PerformanceModel) -> None:
    """OEI Tables 14-16: what the model matches (±10 %) and what cannot be matched.

    Matched: the 10 kft Vmax (Table 14: 0.50), the 10 kft best range (Table 15: 1587 nm),
    the sea-level and 5 kft best range (1318, 1454 nm), the OEI ceiling (≈ 12,000 ft) and the
    Vmca (above).
    Not matched, because the thesis contradicts itself:
    * Table 15's best-range Mach at 10 kft (0.53) exceeds its own Vmax (Table 14: 0.50), so no
      consistent model can put the optimum there;
    * Table 15's OEI endurance (5.76 h at 10 kft) exceeds what its own SFC model gives even for
      the CLEAN drag polar (5.55 h at M 0.40): it cannot hold once trim drag is added;
    * Table 14's OEI Vmin (0.21-0.31) implies trim drag falling at low speed, where the
      rudder and aileron (Eq. 24/25) grow as 1/q.
    """
    h10 = 10000 * FT_TO_M
    env = speed_envelope(thesis, h10, MTOW, EngineOut.RIGHT)
    assert env.max_level_mach == pytest.approx(0.50, rel=0.10)                  # Table 14
    for ft, rng in ((0, 1318), (5000, 1454), (10000, 1587)):                     # Table 15
        r = optimum(thesis, Objective.RANGE, ft * FT_TO_M, MTOW, FINAL, EngineOut.RIGHT)
        assert r.range_m / NM_TO_M == pytest.approx(rng, rel=0.10), ft
    assert ceiling_m(thesis, MTOW, EngineOut.RIGHT) / FT_TO_M == pytest.approx(12000, rel=0.10)
    # the contradiction, held on the model (a constant against a constant proves nothing):
    # Table 15's 10 kft best-range Mach 0.53 is beyond the Vmax the model shares with Table 14,
    # and the model's own optimum stays inside its envelope
    table15_best_range_mach_10k = 0.53
    r10 = optimum(thesis, Objective.RANGE, h10, MTOW, FINAL, EngineOut.RIGHT)
    assert r10.mach <= env.max_level_mach + 1e-9 < table15_best_range_mach_10k
    clean = breguet(PerformanceModel(variant="thesis"), 0.40, h10, MTOW, FINAL, EngineOut.NONE)
    lf_aeo = thesis.level_flight(0.40, h10, MTOW, EngineOut.NONE)
    lf_oei = thesis.level_flight(0.40, h10, MTOW, EngineOut.RIGHT)
    # clean drag with the OEI (one-engine) SFC: endurance = AEO endurance x SFC ratio
    clean_oei_sfc_h = float(clean.endurance_s) * float(lf_aeo.sfc_per_s / lf_oei.sfc_per_s) / HOUR
    assert clean_oei_sfc_h < 5.76


# Table 23: Mach -> (load factor, turn radius m), AEO 10 kft MTOW
TABLE23 = {0.4: (1.8, 1192), 0.6: (2.0, 2196), 0.7: (1.97, 3265), 0.75: (1.78, 4048)}


def test_table23_turns(thesis: PerformanceModel) -> None:
    machs = np.array(list(TABLE23))
    turn = sustained_turn(thesis, machs, 10000 * FT_TO_M, MTOW)
    for i, (n, radius) in enumerate(TABLE23.values()):
        assert float(turn.load_factor[i]) == pytest.approx(n, rel=0.03)          # ±3 %
        assert float(turn.radius_m[i]) == pytest.approx(radius, rel=0.03)        # ±3 %
    # below M 0.4 the turn is CLmax-limited (§6.4.2)
    low = sustained_turn(thesis, 0.3, 10000 * FT_TO_M, MTOW)
    assert str(low.limit) == "cl_max"
