"""Issue 13: the calibrated JSBSim 737-300, the geometric lateral derivatives, oei-sim-check."""

from __future__ import annotations

import filecmp
import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ET

import jsbsim
import pytest

from oei_advisor.aircraft.loader import load_aircraft
from oei_advisor.cli import sim_check
from oei_advisor.perf.atmosphere import isa
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.sim.aircraft_737_300 import AIRCRAFT_NAME, build
from oei_advisor.sim.jsbsim_model import (
    AIRCRAFT,
    SHIPPED_AIRCRAFT_DIR,
    InitialConditions,
    Jsbsim737,
)
from oei_advisor.sim.manual_fit import sim_rows
from oei_advisor.sim.steady import SteadyFlight

FT = 0.3048
SHIPPED = SHIPPED_AIRCRAFT_DIR / AIRCRAFT_NAME


def test_the_calibrated_aircraft_is_the_default_and_the_stock_737_stays_selectable():
    assert AIRCRAFT == "737-300"
    assert Jsbsim737(InitialConditions()).fdm.get_model_name() == "737-300"
    stock = Jsbsim737(InitialConditions(), aircraft="737")
    assert stock.fdm.get_model_name() == "737"
    with pytest.raises(ValueError):
        Jsbsim737(InitialConditions(), aircraft="747")


@pytest.mark.parametrize("latitude_deg", [float("nan"), -33.9461, 60.0])
def test_the_start_flies_the_asked_mach_and_altitude_wherever_it_is(latitude_deg):
    """A start position set after the Mach made JSBSim fly M 0.4516 for 0.468 at 34° S (the
    demo off Sydney flew 3.5 % slow). Expected: the scenario's own figures (M 0.468, 10,000 ft
    above sea level, heading 225°); JSBSim's trim may move the Mach by its own 0.1 %."""
    lat = math.radians(latitude_deg)
    lon = math.radians(152.26) if math.isfinite(lat) else float("nan")
    sim = Jsbsim737(InitialConditions(altitude_m=10_000 * FT, mach=0.468,
                                      heading_rad=math.radians(225.0), latitude_rad=lat,
                                      longitude_rad=lon))
    assert sim.fdm["velocities/mach"] == pytest.approx(0.468, rel=1e-3)
    assert sim.fdm["position/h-sl-ft"] == pytest.approx(10_000.0, abs=1.0)
    if math.isfinite(lat):
        assert sim.fdm["position/lat-geod-deg"] == pytest.approx(latitude_deg, abs=1e-6)


def test_shipped_files_are_what_the_builder_makes(tmp_path):
    """Edits go through oei_advisor/sim/aircraft_737_300.py (tools/make_sim_aircraft.py)."""
    built = build(jsbsim.get_default_root_dir(), tmp_path)
    for rel in ("737-300.xml", "Engines/CFM56-3-MCT.xml"):
        assert filecmp.cmp(built / rel, SHIPPED / rel, shallow=False), \
            f"{rel} differs from the builder's output: run tools/make_sim_aircraft.py"


def test_shipped_xml_opens_no_socket_and_marks_every_change():
    root = ET.parse(SHIPPED / "737-300.xml").getroot()
    assert root.find("input") is None
    assert all(o.get("type", "").upper() != "SOCKET" for o in root.iter("output"))
    stock = ET.parse(f"{jsbsim.get_default_root_dir()}/aircraft/737/737.xml").getroot()
    def canonical(e: ET.Element) -> tuple:
        return (e.tag, sorted(e.attrib.items()), " ".join((e.text or "").split()),
                tuple(canonical(c) for c in e if not callable(c.tag)))

    stock_functions = {f.get("name"): canonical(f) for f in stock.iter("function")}
    text = (SHIPPED / "737-300.xml").read_text()
    ours = [f for f in root.iter("function") if f.get("name", "").startswith("aero/")]
    changed = [f.get("name") for f in ours
               if stock_functions.get(f.get("name")) != canonical(f)]
    assert {"aero/coefficient/CD0", "aero/coefficient/CDi", "aero/coefficient/CYdr",
            "aero/coefficient/Cndr", "aero/coefficient/CDwindmill1"} <= set(changed)
    # each changed or added aero function has an "oei_advisor:" comment just before it
    for name in changed:
        before = text[:text.index(f'name="{name}"')]
        assert before.rstrip().rsplit("\n", 2)[-2].strip().startswith("<!-- oei_advisor:"), \
            name
    engine = (SHIPPED / "Engines" / "CFM56-3-MCT.xml").read_text()
    assert engine.count("oei_advisor:") >= 3


def test_a_dead_engine_burns_nothing_and_makes_no_thrust():
    sim = Jsbsim737(InitialConditions(altitude_m=10_000 * FT, mach=0.45,
                                      gross_mass_kg=60_000.0, fuel_mass_kg=8_000.0))
    sim.set_engine_failed(1, True)
    sim.step(5)
    sim.trim()          # a trim once cleared the cutoff (the dead engine then burned 359 kg/h)
    sim.step(600)
    st = sim.state()
    assert st.engines[1].fuel_flow_kgps == 0.0
    assert st.engines[1].thrust_n == 0.0
    assert not st.engines[1].running
    assert st.engines[0].fuel_flow_kgps > 0.3


@pytest.fixture(scope="module")
def rows():
    return {(r.row.table, r.row.altitude_ft): r for r in sim_rows()}


# thesis Table 21 (AEO, the drag-scale fit) and Table 22 (OEI): manual S.R, nm/kg, the 60 t
# entry. The sim is built from the model: agreement by construction. AEO 3 %, OEI 5 %.
@pytest.mark.parametrize("altitude_ft,manual", [(35000, 0.179), (30000, 0.174),
                                                (20000, 0.148), (10000, 0.121)])
def test_aeo_manual_rows_table_21_within_3_percent(rows, altitude_ft, manual):
    r = rows[(21, altitude_ft)]
    assert r.row.specific_range_nmpkg == manual
    assert r.sim_nmpkg == pytest.approx(manual, rel=0.03)


@pytest.mark.parametrize("altitude_ft,manual", [(12000, 0.137), (11000, 0.134),
                                                (10000, 0.132), (8000, 0.128), (6000, 0.124)])
def test_oei_manual_rows_table_22_within_5_percent(rows, altitude_ft, manual):
    r = rows[(22, altitude_ft)]
    assert r.row.specific_range_nmpkg == manual
    assert r.sim_nmpkg == pytest.approx(manual, rel=0.05)


@pytest.mark.parametrize("engine_index,engine_out", [(1, EngineOut.RIGHT), (0, EngineOut.LEFT)])
def test_advised_trim_matches_what_the_sim_needs(engine_index, engine_out):
    """Issue 13 bounds, 10,000 ft, 60 t, zero sideslip: rudder ±25 %, aileron ±50 % or ±0.5°,
    bank toward the live engine ±0.5°."""
    model = PerformanceModel()
    flight = SteadyFlight()
    h = 10_000 * FT
    for mach in (0.39, 0.44, 0.46):
        sp = flight.point(h, mach, 60_000.0, engine_index)
        assert sp is not None and sp.steady
        assert abs(sp.sideslip_rad) < math.radians(0.05)
        lf = model.level_flight(sp.mach, h, 60_000.0, engine_out, atm=isa(h))
        assert float(lf.rudder_rad) == pytest.approx(sp.rudder_rad, rel=0.25)
        assert abs(float(lf.aileron_rad) - sp.aileron_rad) <= max(
            0.5 * abs(sp.aileron_rad), math.radians(0.5))
        assert abs(float(lf.bank_rad) - sp.bank_rad) <= math.radians(0.5)
        # signs: right engine out -> rudder +, aileron -, bank left (toward the live engine)
        sign = 1 if engine_out is EngineOut.RIGHT else -1
        assert sign * sp.rudder_rad > 0 and sign * sp.aileron_rad < 0 and sign * sp.bank_rad < 0


def test_corrected_lateral_derivatives_fit_the_geometry_and_thesis_keeps_table_8():
    ac = load_aircraft()
    corrected = PerformanceModel(ac, "corrected").aircraft.aero
    thesis = PerformanceModel(ac, "thesis").aircraft.aero
    per_deg = 180.0 / math.pi
    # Table 8 as printed (per degree)
    assert thesis.cn_delta_r_per_rad == pytest.approx(-0.0044 * per_deg)
    assert thesis.cy_delta_r_per_rad == pytest.approx(0.003054 * per_deg)
    assert thesis.cl_delta_r_per_rad == pytest.approx(0.0025 * per_deg)
    assert thesis.cn_delta_a_per_rad == pytest.approx(0.000112 * per_deg)
    g = ac.geometry
    b = g.wing.span_m
    fin_arm = -corrected.cn_delta_r_per_rad / corrected.cy_delta_r_per_rad * b
    fin_height = corrected.cl_delta_r_per_rad / corrected.cy_delta_r_per_rad * b
    # Table 8 puts the fin 41.6 m aft and 23.6 m up; the geometry: aft of the CG within half
    # the fuselage, up within the fuselage radius plus the fin span
    assert -thesis.cn_delta_r_per_rad / thesis.cy_delta_r_per_rad * b > g.fuselage.length_m
    assert 0.3 * g.fuselage.length_m < fin_arm < 0.55 * g.fuselage.length_m
    assert 0 < fin_height < g.fuselage.max_diameter_m / 2 + g.vertical_tail.span_m
    # aileron yaw is adverse: a roll to the right (Cl > 0) yaws the nose left (Cn < 0)
    assert corrected.cl_delta_a_per_rad > 0 and corrected.cn_delta_a_per_rad < 0
    # the derivation: Cyδr = CLαv τr ηv Sv/S with 2.5/rad, 0.465, 0.95
    assert corrected.cy_delta_r_per_rad == pytest.approx(
        2.5 * 0.465 * 0.95 * g.vertical_tail.area_m2 / g.wing.area_m2, rel=0.01)


@pytest.mark.parametrize("alt_ft,engine", [(10000, "right"), (10000, "left"), (6000, "right"),
                                            (6000, "left")])
def test_sim_check_optima_within_2_percent(alt_ft, engine):
    """oei-sim-check, short: a coarser sweep and no manual rows. Target: 2 %. Run as the user
    runs it: its stdout must be JSON alone (JSBSim's messages go to stderr)."""
    proc = subprocess.run([sys.executable, "-m", "oei_advisor.cli.sim_check", "--alt-ft",
                           str(alt_ft), "--engine-out", engine, "--mach-step", "0.02",
                           "--no-manual-rows", "--json"], capture_output=True, text=True,
                          timeout=300)
    rc = proc.returncode
    out = json.loads(proc.stdout)
    for key in ("sim_best_endurance_mach", "sim_best_range_mach", "advised_best_endurance_mach",
                "advised_best_range_mach", "sim_fuel_flow_kgph_by_mach", "perf_factor",
                "manual_rows"):
        assert key in out
    assert abs(out["advised_best_endurance_mach"] / out["sim_best_endurance_mach"] - 1) <= 0.02
    assert abs(out["advised_best_range_mach"] / out["sim_best_range_mach"] - 1) <= 0.02
    # the sim's own optima come from its own sweep: best endurance = least fuel flow
    flows = {float(m): f for m, f in out["sim_fuel_flow_kgph_by_mach"].items()}
    least = min(flows, key=flows.get)
    assert abs(out["sim_best_endurance_mach"] - least) <= 0.02 + 1e-9
    assert 0.9 < out["perf_factor"] < 1.1 and out["perf_factor_samples"] > 100
    assert rc == 0 and out["passed"]


def test_sim_check_refuses_bad_arguments(capsys):
    assert sim_check.main(["--mass-kg", "1e300"]) == 2
    assert "oei-sim-check" in capsys.readouterr().err
