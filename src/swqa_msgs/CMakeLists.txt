cmake_minimum_required(VERSION 3.21)
project(swqa_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ReferenceState.msg"
  "msg/PlantState.msg"
  "msg/MeasuredState.msg"
  "msg/ControlCommand.msg"
  "msg/ControllerStatus.msg"
  DEPENDENCIES std_msgs
)

# The PyPI wheels of the message packages export include directories of the machine
# that built them (/opt/python/...). Replace those, for this build only, with this
# interpreter's Python and NumPy include directories. A no-op on an apt-installed ROS.
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
get_property(_swqa_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_target IN LISTS _swqa_imported)
  get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
  if(_dirs)
    set(_kept "")
    set(_patched FALSE)
    foreach(_dir IN LISTS _dirs)
      if(_dir MATCHES "^/opt/python/")
        set(_patched TRUE)
      else()
        list(APPEND _kept "${_dir}")
      endif()
    endforeach()
    if(_patched)
      list(APPEND _kept ${Python3_INCLUDE_DIRS} ${Python3_NumPy_INCLUDE_DIRS})
      set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
    endif()
  endif()
endforeach()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
