# GoogleTest suites for the CANopen slave (firmware/canopen): one executable
# per *_test.cc, each driving Nodes over the in-memory HAL of
# tests/firmware/testing (node_harness.h).
find_package(GTest REQUIRED)
include(${PROJECT_SOURCE_DIR}/tests/firmware/testing/cdra_test_hal.cmake)
include(${PROJECT_SOURCE_DIR}/cmake/cdra_od.cmake)

# A second dictionary, from test.eds, for what protocol/cdra.eds does not
# exercise (write-only objects, 64-bit types, event-driven PDOs ...).
set(TEST_OD_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
cdra_od(${CMAKE_CURRENT_SOURCE_DIR}/test.eds ${TEST_OD_DIR} test_od
        cdra::canopen::test_od "Generating the unit-test object dictionary")
add_library(cdra_canopen_test_od STATIC ${TEST_OD_SOURCES})
target_include_directories(cdra_canopen_test_od PUBLIC ${TEST_OD_DIR})
target_link_libraries(cdra_canopen_test_od PUBLIC cdra_canopen)

# protocol/vectors/*.jsonl as replay steps for vectors_test.
file(GLOB CDRA_VECTOR_FILES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/protocol/vectors/*.jsonl)
set(CDRA_VECTOR_STEPS ${CMAKE_CURRENT_BINARY_DIR}/vector_steps.txt)
add_custom_command(
  OUTPUT ${CDRA_VECTOR_STEPS}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/vectors_to_steps.py
          ${PROJECT_SOURCE_DIR}/protocol/cdra.eds ${CDRA_VECTOR_STEPS}
          ${CDRA_VECTOR_FILES}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vectors_to_steps.py
          ${PROJECT_SOURCE_DIR}/tests/firmware/testing/vector_steps.py
          ${PROJECT_SOURCE_DIR}/protocol/cdra.eds ${CDRA_VECTOR_FILES}
  COMMENT "Converting the protocol frame vectors")
add_custom_target(cdra_canopen_vector_steps DEPENDS ${CDRA_VECTOR_STEPS})

file(GLOB CDRA_CANOPEN_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${CDRA_CANOPEN_TESTS})
  get_filename_component(name ${src} NAME_WE)
  set(target canopen_${name})
  add_executable(${target} ${src})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(${target} PRIVATE cdra_canopen cdra_canopen_test_od
                        cdra_test_hal GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    CDRA_VECTOR_STEPS="${CDRA_VECTOR_STEPS}")
  add_dependencies(${target} cdra_canopen_vector_steps)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
endforeach()
