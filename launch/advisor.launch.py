"""Start the OEI advisor alone (for a real air-data computer / FADEC adapter, or a player).

    ros2 launch oei_advisor advisor.launch.py [params_file:=...] [namespace:=...]
                                              [use_sim_time:=true]
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description() -> LaunchDescription:
    share = get_package_share_directory("oei_advisor")
    return LaunchDescription([
        DeclareLaunchArgument("params_file",
                              default_value=os.path.join(share, "config",
                                                         "advisor.params.yaml")),
        DeclareLaunchArgument("namespace", default_value=""),
        DeclareLaunchArgument("use_sim_time", default_value="false"),
        Node(package="oei_advisor", executable="advisor", name="oei_advisor",
             namespace=LaunchConfiguration("namespace"),
             parameters=[LaunchConfiguration("params_file"),
                         {"use_sim_time": LaunchConfiguration("use_sim_time")}],
             output="screen"),
    ])
