cmake_minimum_required(VERSION 3.21)  # 3.21: DIRECTORY property IMPORTED_TARGETS
project(taskalloc_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)

set(TASKALLOC_MSG_DEPENDENCIES std_msgs builtin_interfaces)

# ---------------------------------------------------------------------------
# THE list of interfaces. Add a new .msg/.srv here (and nowhere else).
# ---------------------------------------------------------------------------
set(TASKALLOC_INTERFACES
  "msg/RobotSensors.msg"
  "msg/WheelCommand.msg"
  "msg/Genotype.msg"
  "msg/TrialFitness.msg"
  "msg/TrialPhase.msg"
  "msg/EvolutionProgress.msg"
  "srv/SetGenotype.srv"
  "srv/Trigger.srv"
  "srv/StartTrial.srv"
  "srv/PlaceRobots.srv"
)

rosidl_generate_interfaces(${PROJECT_NAME}
  ${TASKALLOC_INTERFACES}
  DEPENDENCIES ${TASKALLOC_MSG_DEPENDENCIES}
)

ament_export_dependencies(rosidl_default_runtime)

# ---------------------------------------------------------------------------
# The ROS 2 wheels from PyPI export their Python type-support targets
# (<pkg>::<pkg>__rosidl_generator_py) with the include directories of the machine that built
# the wheels (/opt/python/cp311-cp311/...), which do not exist here, and CMake then refuses to
# generate. Replace each missing directory with this Python's and numpy's include
# directories. On a regular ROS install every directory exists and nothing changes.
# (Done last, so it also covers the packages rosidl_generate_interfaces finds itself.)
# ---------------------------------------------------------------------------
find_package(Python3 REQUIRED COMPONENTS Interpreter Development NumPy)
get_property(_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_tgt IN LISTS _imported)
  if(NOT _tgt MATCHES "__rosidl_generator_py$")
    continue()
  endif()
  get_target_property(_dirs ${_tgt} INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT _dirs)
    continue()
  endif()
  set(_kept "")
  set(_missing FALSE)
  foreach(_d IN LISTS _dirs)
    if(EXISTS "${_d}")
      list(APPEND _kept "${_d}")
    else()
      set(_missing TRUE)
    endif()
  endforeach()
  if(_missing)
    list(APPEND _kept ${Python3_INCLUDE_DIRS} ${Python3_NumPy_INCLUDE_DIRS})
    list(REMOVE_DUPLICATES _kept)
    set_target_properties(${_tgt} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
  endif()
endforeach()

ament_package()
