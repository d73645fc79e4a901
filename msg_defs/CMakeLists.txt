cmake_minimum_required(VERSION 3.8)
project(oei_advisor_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/AirData.msg"
  "msg/EngineStatus.msg"
  "msg/EngineState.msg"
  "msg/AdvisoryStatus.msg"
  "msg/SpeedAdvisory.msg"
  "msg/TrimSolution.msg"
  "msg/TrimAdvisory.msg"
  "msg/TurnSideMargins.msg"
  "msg/TurnAdvisory.msg"
  "msg/ControlSurfaces.msg"
  "msg/DiversionOption.msg"
  "msg/Diversion.msg"
  "srv/SetEngineFailure.srv"
  "srv/EvaluateCondition.srv"
  "srv/PlanPatrol.srv"
  "srv/PlanDiversion.srv"
  DEPENDENCIES std_msgs builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
