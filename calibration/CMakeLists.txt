# The calibration library (thesis chapter 6): Ceres cost functors written
# over the templated core, the solvers that build problems from them, and the
# thesis's own linearised methods kept as references. Header-only, like the
# core; the firmware never links it (it needs Ceres). The host extension
# (host/CMakeLists.txt) and tests/calibration include it.
find_package(Ceres 2.1 REQUIRED)
add_library(cdra_calibration INTERFACE)
target_include_directories(cdra_calibration INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cdra_calibration INTERFACE cdra_core Ceres::ceres)
