# GoogleTest suites for the module-controller application: one executable
# per *_test.cc, each linked with the in-memory HAL doubles of
# tests/firmware/testing.
find_package(GTest REQUIRED)
include(${PROJECT_SOURCE_DIR}/tests/firmware/testing/cdra_test_hal.cmake)

# The protocol frame vectors the application decides, as replay steps for
# app_vectors_test (app_vectors.py says which and how).
file(GLOB CDRA_VECTOR_FILES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/protocol/vectors/*.jsonl)
set(CDRA_APP_VECTOR_STEPS ${CMAKE_CURRENT_BINARY_DIR}/app_vector_steps.txt)
add_custom_command(
  OUTPUT ${CDRA_APP_VECTOR_STEPS}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/app_vectors.py
          ${CDRA_APP_VECTOR_STEPS} ${CDRA_VECTOR_FILES}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app_vectors.py ${CDRA_VECTOR_FILES}
          ${PROJECT_SOURCE_DIR}/tests/firmware/testing/vector_steps.py
  COMMENT "Converting the application's protocol vectors")
add_custom_target(cdra_app_vector_steps DEPENDS ${CDRA_APP_VECTOR_STEPS})

file(GLOB CDRA_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${CDRA_APP_TESTS})
  get_filename_component(name ${src} NAME_WE)
  set(target app_${name})
  add_executable(${target} ${src})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  # GCC 12 misreports the unused tail of Eigen's fixed-maximum storage
  # (JointVector<float>, at most 3 entries) as uninitialised or out of
  # bounds once inlined into a test; see firmware/app/CMakeLists.txt.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE
      -Wno-maybe-uninitialized -Wno-array-bounds)
  endif()
  target_compile_definitions(${target} PRIVATE
    CDRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CDRA_APP_VECTOR_STEPS="${CDRA_APP_VECTOR_STEPS}")
  add_dependencies(${target} cdra_app_vector_steps)
  target_link_libraries(${target} PRIVATE cdra_app cdra_test_hal
                        GTest::gtest_main)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
endforeach()

# The application's sources must also compile for the Cortex-M4F with the
# flags of issue 2 (no exceptions, no RTTI, -Wdouble-promotion -Werror).
find_program(CDRA_ARM_GXX arm-none-eabi-g++)
if(CDRA_ARM_GXX)
  file(GLOB CDRA_APP_SOURCES CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/firmware/app/src/*.cc)
  set(CDRA_ARM_INCLUDES
      ${PROJECT_SOURCE_DIR}/firmware/app/include
      ${PROJECT_SOURCE_DIR}/firmware/core/include
      ${PROJECT_SOURCE_DIR}/firmware/hal/include
      ${PROJECT_SOURCE_DIR}/firmware/canopen/include
      ${CMAKE_BINARY_DIR}/generated
      ${CMAKE_BINARY_DIR}/firmware/canopen/generated
      ${EIGEN3_INCLUDE_DIR})
  add_test(NAME app_arm_compile
           COMMAND ${CMAKE_COMMAND}
                   -DCOMPILER=${CDRA_ARM_GXX}
                   "-DSOURCES=${CDRA_APP_SOURCES}"
                   "-DINCLUDES=${CDRA_ARM_INCLUDES}"
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/arm
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/arm_compile.cmake)
endif()
