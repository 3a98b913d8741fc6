# boards/sim: the module controller as a Linux process (cdra-sim), running
# the real firmware application (cdra_app) against a plant model on a
# virtual CAN bus and a virtual clock. See README.md.
if(NOT TARGET cdra_app OR NOT TARGET cdra_canopen)
  message(STATUS "boards/sim: skipped (needs cdra_app and cdra_canopen)")
  return()
endif()

set(CDRA_SIM_WARNINGS -Wall -Wextra -Werror)

file(GLOB CDRA_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
list(REMOVE_ITEM CDRA_SIM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cc)
add_library(cdra_sim_board STATIC ${CDRA_SIM_SOURCES})
target_include_directories(cdra_sim_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cdra_sim_board PUBLIC cdra_app cdra_core cdra_hal)
target_compile_options(cdra_sim_board PRIVATE ${CDRA_SIM_WARNINGS})

add_executable(cdra-sim src/main.cc)
target_link_libraries(cdra-sim PRIVATE cdra_sim_board)
target_compile_options(cdra-sim PRIVATE ${CDRA_SIM_WARNINGS})

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  # The in-memory CAN port, storage and e-stop the tests drive the
  # simulation over.
  include(${PROJECT_SOURCE_DIR}/tests/firmware/testing/cdra_test_hal.cmake)
  file(GLOB CDRA_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cc)
  foreach(src ${CDRA_SIM_TESTS})
    get_filename_component(name ${src} NAME_WE)
    set(target sim_${name})
    add_executable(${target} ${src})
    target_compile_options(${target} PRIVATE ${CDRA_SIM_WARNINGS})
    # CDRA_PYTHON: the interpreter with the arm package, for arm_to_truth.py.
    target_compile_definitions(${target} PRIVATE
      CDRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      CDRA_PYTHON="${Python3_EXECUTABLE}")
    target_link_libraries(${target} PRIVATE cdra_sim_board cdra_test_hal
                          GTest::gtest_main)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
  endforeach()

  # The udp_multicast backend against real python-can, in a private network
  # namespace (tests/sim/test_udp_interop.py; it skips where it cannot make
  # one).
  add_test(NAME sim_udp_interop
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/sim
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(sim_udp_interop PROPERTIES
    ENVIRONMENT "CDRA_SIM=$<TARGET_FILE:cdra-sim>"
    TIMEOUT 300)
endif()
