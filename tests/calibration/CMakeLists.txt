# GoogleTest suites for the calibration library: one executable per
# *_test.cc file, as in tests/core.
find_package(GTest REQUIRED)

file(GLOB CDRA_CALIBRATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${CDRA_CALIBRATION_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror -Wno-maybe-uninitialized)
  target_link_libraries(${name} PRIVATE cdra_calibration GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
