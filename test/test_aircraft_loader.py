"""The aircraft YAML loader: SI conversion, validation with clear errors, a second aircraft."""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path

import pytest
import yaml

from oei_advisor.aircraft import AircraftDataError, load_aircraft
from oei_advisor.perf.model import PerformanceModel

BUNDLED = yaml.safe_load(resources.files("oei_advisor.aircraft").joinpath("b737_300.yaml")
                         .read_text())


def _write(tmp_path: Path, data: dict) -> Path:
    path = tmp_path / "aircraft.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_bundled_aircraft_in_si() -> None:
    ac = load_aircraft()
    assert ac.geometry.wing.area_m2 == 105.4                                # Table 2
    assert ac.geometry.wing.sweep_quarter_chord_rad == pytest.approx(math.radians(25.0))
    assert ac.aero.cn_delta_r_per_rad == pytest.approx(-0.0044 * 180 / math.pi)  # Table 8
    assert ac.limits.rudder_rad == pytest.approx(math.radians(15.0))
    assert set(ac.variants) == {"thesis", "corrected"}


def test_unit_slip_is_rejected(tmp_path: Path) -> None:
    data = yaml.safe_load(yaml.safe_dump(BUNDLED))
    data["geometry"]["wing"]["span_m"] = 94.75        # feet typed as metres
    data["geometry"]["wing"]["area_m2"] = 1134.5      # ft²
    with pytest.raises(AircraftDataError, match=r"geometry.wing.area_m2 .* outside"):
        load_aircraft(_write(tmp_path, data))


@pytest.mark.parametrize("mutate,match", [
    (lambda d: d["aerodynamics"].pop("cd0_clean"), "missing key 'cd0_clean'"),
    (lambda d: d["aerodynamics"].__setitem__("cd0_clena", 0.016), "unknown key"),
    (lambda d: d["variants"]["thesis"].__setitem__("sfc_model", "magic"), "sfc_model"),
    (lambda d: d.pop("propulsion"), "propulsion"),
    (lambda d: d["aerodynamics"].__setitem__("cd0_clean", "0.016"), "expected a number"),
])
def test_bad_files_are_reported(tmp_path: Path, mutate, match: str) -> None:
    data = yaml.safe_load(yaml.safe_dump(BUNDLED))
    mutate(data)
    with pytest.raises(AircraftDataError, match=match):
        load_aircraft(_write(tmp_path, data))


def test_unknown_variant_named() -> None:
    with pytest.raises(AircraftDataError, match="unknown model variant 'fast'"):
        PerformanceModel(variant="fast")


def test_second_aircraft_without_code_changes(tmp_path: Path) -> None:
    """A bigger-winged derivative: the same code gives a lower stall speed and a higher
    ceiling, purely from the data file."""
    data = yaml.safe_load(yaml.safe_dump(BUNDLED))
    data["name"] = "Hypothetical 737 derivative"
    data["geometry"]["wing"]["area_m2"] = 125.0
    data["propulsion"]["static_thrust_sea_level_n"] = 120_000.0
    other = load_aircraft(_write(tmp_path, data))
    from oei_advisor.perf.envelope import ceiling_m, stall_tas_mps
    from oei_advisor.perf.model import EngineOut

    base, new = PerformanceModel(), PerformanceModel(other)
    assert float(stall_tas_mps(new, 3000.0, 60000.0)) < float(stall_tas_mps(base, 3000.0, 60000.0))
    assert ceiling_m(new, 60000.0, EngineOut.RIGHT) > ceiling_m(base, 60000.0, EngineOut.RIGHT)
