# The cdra Python extension cdra._core: nanobind bindings of the header-only
# C++ core in ../firmware/core/include. Built by scikit-build-core (see
# pyproject.toml); there is no second implementation of the model in Python.
cmake_minimum_required(VERSION 3.22)
project(cdra_host LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
# Without build isolation nanobind is a plain site package: ask it where its
# CMake config lives.
if(NOT nanobind_DIR)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
    OUTPUT_STRIP_TRAILING_WHITESPACE
    OUTPUT_VARIABLE nanobind_DIR)
endif()
find_package(nanobind CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)  # the calibration solvers (../calibration)

set(CDRA_CORE_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/../firmware/core/include)
if(NOT EXISTS ${CDRA_CORE_INCLUDE}/cdra/core/types.h)
  message(FATAL_ERROR "cdra core headers not found at ${CDRA_CORE_INCLUDE}: "
                      "build the host package from the cdra repository")
endif()
set(CDRA_CALIBRATION_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/../calibration/include)

nanobind_add_module(_core NB_STATIC NOMINSIZE
  src/main.cc
  src/geometry.cc
  src/cable_kinematics.cc
  src/tension_closure.cc
  src/tilt_torsion.cc
  src/module_joints.cc
  src/forward_kinematics.cc
  src/inverse_kinematics.cc
  src/velocity.cc
  src/statics.cc
  src/tension_distribution.cc
  src/position_cables.cc
  src/gravity.cc
  src/lie.cc
  src/pose.cc
  src/module_calibration.cc
  src/arm_calibration.cc)
target_include_directories(_core PRIVATE ${CDRA_CORE_INCLUDE} ${CDRA_CALIBRATION_INCLUDE}
                                         ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_core PRIVATE Eigen3::Eigen Ceres::ceres)
target_compile_definitions(_core PRIVATE EIGEN_MPL2_ONLY)
target_compile_options(_core PRIVATE -Wall -Wextra)

install(TARGETS _core LIBRARY DESTINATION cdra)
