"""The JSBSim sim bridge, the advisor and the recorder together (real time by default).

    ros2 launch oei_advisor sim_demo.launch.py [bag:=/tmp/oei_demo_bag] [rtf:=1.0]
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

RECORDED = ["/air_data", "/engine_state", "/sim/control_surfaces", "/advisor/speed",
            "/advisor/trim", "/advisor/turn", "/diagnostics"]


def generate_launch_description() -> LaunchDescription:
    share = get_package_share_directory("oei_advisor")
    config = os.path.join(share, "config")
    sim_time = {"use_sim_time": True}
    return LaunchDescription([
        DeclareLaunchArgument("bag", default_value="/tmp/oei_demo_bag"),
        DeclareLaunchArgument("rtf", default_value="1.0"),
        Node(package="oei_advisor", executable="sim_bridge", name="oei_sim_bridge",
             parameters=[os.path.join(config, "sim_demo.params.yaml"),
                         {"real_time_factor": LaunchConfiguration("rtf")}], output="screen"),
        Node(package="oei_advisor", executable="advisor", name="oei_advisor",
             parameters=[os.path.join(config, "advisor.params.yaml"), sim_time],
             output="screen"),
        ExecuteProcess(cmd=["ros2", "run", "oei_advisor", "recorder", "-o",
                            LaunchConfiguration("bag"), *RECORDED, "--ros-args", "-p",
                            "use_sim_time:=true"], output="screen"),
    ])
