# The C++-only side of `make bench`: times the core's arm IK, module FK and
# tension-closure check on the inputs bench/run.py generates. A project of its
# own (not part of the main build or `make test`), built in Release.
cmake_minimum_required(VERSION 3.22)
project(cdra_bench LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(CDRA_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
include(${CDRA_ROOT}/cmake/cdra_python.cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The default arm as C++, by the same rule as the main build.
include(${CDRA_ROOT}/cmake/cdra_arm_header.cmake)
cdra_arm_header(${CDRA_ROOT})

add_executable(cdra_bench cdra_bench.cc ${CDRA_ARM_HEADER})
target_include_directories(cdra_bench PRIVATE
  ${CDRA_ROOT}/firmware/core/include ${CDRA_GENERATED_DIR})
target_link_libraries(cdra_bench PRIVATE Eigen3::Eigen)
target_compile_definitions(cdra_bench PRIVATE EIGEN_MPL2_ONLY)
target_compile_options(cdra_bench PRIVATE -Wall -Wextra)
