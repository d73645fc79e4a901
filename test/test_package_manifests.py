"""Issue 2: both package.xml files parse with catkin_pkg and the exec_depends cover the imports."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

from catkin_pkg.package import parse_package

ROOT = Path(__file__).resolve().parents[1]

# import name -> rosdep key. An import missing from here and from the stdlib fails the test,
# so a new dependency cannot slip in without a package.xml entry.
ROSDEP_KEYS = {
    "numpy": "python3-numpy",
    "scipy": "python3-scipy",
    "yaml": "python3-yaml",
    "matplotlib": "python3-matplotlib",
    "rich": "python3-rich",
    "rclpy": "rclpy",
    "std_msgs": "std_msgs",
    "geometry_msgs": "geometry_msgs",
    "lifecycle_msgs": "lifecycle_msgs",
    "diagnostic_msgs": "diagnostic_msgs",
    "rosgraph_msgs": "rosgraph_msgs",
    "builtin_interfaces": "builtin_interfaces",
    "rcl_interfaces": "rcl_interfaces",
    "sensor_msgs": "sensor_msgs",
    "pyproj": "python3-pyproj",
    "oei_advisor_msgs": "oei_advisor_msgs",
    "ament_index_python": "ament_index_python",
    "launch": "launch",
    "launch_ros": "launch_ros",
}
# no rosdep key exists for these (issue 12: the "-pip" keys we had declared were invented):
# they must be pinned in requirements.lock and named in the README as pip-only
PIP_ONLY = {"jsbsim": "jsbsim", "mcap": "mcap", "mcap_ros2": "mcap-ros2-support",
            "zstandard": "zstandard", "rosbags": "rosbags", "foxglove": "foxglove-sdk",
            "airportsdata": "airportsdata", "dask": "dask", "distributed": "distributed",
            "pyarrow": "pyarrow"}


def _imports(package_dir: Path) -> set[str]:
    names: set[str] = set()
    for path in package_dir.rglob("*.py"):
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names.update(alias.name.split(".")[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split(".")[0])
    return names - set(sys.stdlib_module_names) - {"oei_advisor", "__future__"}


def test_manifests_parse() -> None:
    python_pkg = parse_package(str(ROOT / "package.xml"))
    msgs_pkg = parse_package(str(ROOT / "msg_defs" / "package.xml"))
    assert python_pkg.name == "oei_advisor" and python_pkg.package_format == 3
    assert msgs_pkg.name == "oei_advisor_msgs" and msgs_pkg.package_format == 3
    assert python_pkg.get_build_type() == "ament_python"
    assert msgs_pkg.get_build_type() == "ament_cmake"
    assert "rosidl_interface_packages" in [g.name for g in msgs_pkg.member_of_groups]
    python_pkg.validate()
    msgs_pkg.validate()


def test_exec_depends_cover_imports() -> None:
    pkg = parse_package(str(ROOT / "package.xml"))
    declared = {d.name for d in pkg.exec_depends} | {d.name for d in pkg.run_depends}
    imported = _imports(ROOT / "oei_advisor") | _imports(ROOT / "launch")
    lock = (ROOT / "requirements.lock").read_text().lower()
    readme = (ROOT / "README.md").read_text()
    for name in sorted(imported & set(PIP_ONLY)):
        assert f"{PIP_ONLY[name]}==" in lock, f"{name} is not pinned in requirements.lock"
        assert f"`{PIP_ONLY[name]}`" in readme, f"the README does not name {name} as pip-only"
    imported -= set(PIP_ONLY)
    unknown = sorted(name for name in imported if name not in ROSDEP_KEYS)
    assert not unknown, f"imports without a rosdep mapping in this test: {unknown}"
    invented = sorted(d for d in declared if d.endswith("-pip"))
    assert not invented, f"rosdep keys that do not exist: {invented}"
    assert "ros2cli" in declared, "`ros2 run` / `ros2 launch` need ros2cli"
    missing = sorted(ROSDEP_KEYS[name] for name in imported if ROSDEP_KEYS[name] not in declared)
    assert not missing, f"package.xml lacks exec_depend for: {missing}"


def test_msgs_manifest_depends_on_std_msgs() -> None:
    pkg = parse_package(str(ROOT / "msg_defs" / "package.xml"))
    assert "std_msgs" in {d.name for d in pkg.build_depends}
    assert "rosidl_default_runtime" in {d.name for d in pkg.exec_depends}
