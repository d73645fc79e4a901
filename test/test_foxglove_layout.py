"""Issue 14: config/foxglove_layout.json shows what the issue asks, and every message path in
it names a field that the topic's message has (so it works live and on a recorded bag)."""

from __future__ import annotations

import json
from pathlib import Path

from oei_advisor.bag.msgdefs import SEPARATOR as DEFINITION_SEPARATOR
from oei_advisor.bag.msgdefs import full_definition
from oei_advisor.nodes.foxglove_node import TOPICS, type_name

LAYOUT = Path(__file__).resolve().parents[1] / "config" / "foxglove_layout.json"
SEPARATOR = f"\n{DEFINITION_SEPARATOR}\n"


def _fields(type_: str) -> dict[str, str]:
    """{field: type} of a message, nested types as 'pkg/Name'."""
    main = full_definition(type_).split(SEPARATOR)[0]
    out = {}
    for line in main.splitlines():
        line = line.split("#")[0].strip()
        if line and "=" not in line.split()[-1] and len(line.split()) >= 2:
            typ, name = line.split()[:2]
            out[name] = typ
    return out


def _resolve(path: str) -> None:
    topic, _, fields = path.partition(".")
    topics = {("/" + t.lstrip("/")): type_name(cls) for t, cls, _ in TOPICS}
    assert topic in topics, f"{path}: the bridge does not serve {topic}"
    type_ = topics[topic]
    for name in fields.split("."):
        fields_of = _fields(type_)
        assert name in fields_of, f"{path}: {type_} has no field {name}"
        typ = fields_of[name].rstrip("[]")
        if "/" in typ or typ[0].isupper():
            pkg, _, short = typ.rpartition("/")
            type_ = f"{pkg or type_.split('/')[0]}/msg/{short}"


def test_layout_paths_exist_and_cover_the_issue():
    doc = json.loads(LAYOUT.read_text())
    paths = []
    for panel in doc["configById"].values():
        paths += [p["value"] for p in panel.get("paths", [])]
        paths += [panel[k] for k in ("path", "topicPath") if k in panel]
    for p in paths:
        _resolve(p)
    text = " ".join(paths)
    for needed in ("/air_data.true_airspeed_mps", "/advisor/speed.target_tas_mps",   # speeds
                   "/advisor/speed.vmca_tas_mps", "/advisor/speed.max_level_tas_mps",  # envelope
                   "/advisor/trim.present.rudder_rad",                                  # trim
                   "/advisor/turn.preferred_side", "/advisor/speed.status.validity",
                   "/advisor/speed.perf_factor"):
        assert needed in text
    # every panel the layout tree places is configured, and every configured one is placed
    placed = set()

    def walk(node) -> None:
        if isinstance(node, str):
            placed.add(node)
        else:
            walk(node["first"])
            walk(node["second"])
    walk(doc["layout"])
    assert placed == set(doc["configById"])


def test_the_map_shows_the_diversion_and_the_position():
    """The Map panel (Foxglove's, GeoJSON and NavSatFix layers): the aircraft's position,
    which oei-foxglove serves as a ros2msg channel, and the diversion's GeoJSON channel."""
    from oei_advisor.nodes.foxglove_node import MAP_TOPIC

    doc = json.loads(LAYOUT.read_text())
    maps = [c for k, c in doc["configById"].items() if k.startswith("map!")]
    assert len(maps) == 1
    served = {"/" + t.lstrip("/") for t, _, _ in TOPICS} | {"/" + MAP_TOPIC}
    assert set(maps[0]["topics"]) == {"/position", "/" + MAP_TOPIC} <= served
    assert maps[0]["followTopic"] == "/position"
