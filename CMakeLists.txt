# cdra: firmware core, its tests and the tools that generate code from the
# project's declarations. The host extension (host/) has its own CMake
# project, built by scikit-build-core, which includes firmware/core too.
cmake_minimum_required(VERSION 3.22)
project(cdra LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

set(CDRA_ROOT ${PROJECT_SOURCE_DIR})
include(cmake/cdra_python.cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(firmware)
add_subdirectory(calibration)  # needs Ceres; the firmware never links it
if(EXISTS ${PROJECT_SOURCE_DIR}/protocol/CMakeLists.txt)
  add_subdirectory(protocol)  # the DBC generated from the EDS
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests/core)
  add_subdirectory(tests/calibration)
  foreach(part canopen app)
    if(EXISTS ${PROJECT_SOURCE_DIR}/tests/firmware/${part}/CMakeLists.txt)
      add_subdirectory(tests/firmware/${part})
    endif()
  endforeach()
endif()

if(EXISTS ${PROJECT_SOURCE_DIR}/boards/sim/CMakeLists.txt)
  add_subdirectory(boards/sim)
endif()
