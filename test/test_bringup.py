"""Issue 7: the launch files import-check (launch is not on PyPI: parsed, not run), and the
params YAML files load into the nodes' declared parameters."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
import rclpy
import yaml
from rclpy.parameter import Parameter

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("name", ["advisor.launch.py", "sim_demo.launch.py"])
def test_launch_file_parses_and_names_real_executables(name: str) -> None:
    tree = ast.parse((ROOT / "launch" / name).read_text())
    funcs = [n.name for n in tree.body if isinstance(n, ast.FunctionDef)]
    assert "generate_launch_description" in funcs
    executables = {kw.value.value for node in ast.walk(tree) if isinstance(node, ast.Call)
                   for kw in node.keywords if kw.arg == "executable"}
    setup = (ROOT / "setup.py").read_text()
    for exe in executables:
        assert f'"{exe} = ' in setup, f"{exe} is not a console script in setup.py"


def _load(node_cls, params_file: Path, node_name: str, **kwargs):
    data = yaml.safe_load(params_file.read_text())[node_name]["ros__parameters"]
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = node_cls(context=context, **kwargs)
        declared = {name for name in node._parameters}
        missing = sorted(set(data) - declared)
        assert not missing, f"{params_file.name} sets undeclared parameters {missing}"
        overrides = [Parameter(k, value=v) for k, v in data.items()]
        node.destroy_node()
        node = node_cls(context=context, parameter_overrides=overrides, **kwargs)
        for k, v in data.items():
            assert node.get_parameter(k).value == v, k
        node.destroy_node()
        return data
    finally:
        rclpy.shutdown(context=context)


def test_advisor_params_yaml_loads_into_declared_parameters() -> None:
    from oei_advisor.nodes.advisor_node import PARAMETERS, AdvisorNode

    data = _load(AdvisorNode, ROOT / "config" / "advisor.params.yaml", "oei_advisor")
    assert set(data) == set(PARAMETERS), "the example file lists every advisor parameter"


def test_sim_params_yaml_loads_into_declared_parameters() -> None:
    from oei_advisor.nodes.sim_bridge_node import SimBridgeNode

    _load(SimBridgeNode, ROOT / "config" / "sim_demo.params.yaml", "oei_sim_bridge")
