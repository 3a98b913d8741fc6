# GoogleTest suites for the core: one executable per *_test.cc file, so each
# concept's tests live in their own file without touching this list.
find_package(GTest REQUIRED)
find_package(Ceres REQUIRED)  # ceres::Jet instantiations (jet_test.cc)

file(GLOB CDRA_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${CDRA_CORE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # -Wmaybe-uninitialized: GCC 12 misreports the unused tail of Eigen's
  # fixed-maximum storage (e.g. q(2) of a 1-DOF JointVector) as uninitialised.
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror -Wno-maybe-uninitialized)
  target_link_libraries(${name} PRIVATE cdra_core GTest::gtest_main Ceres::ceres)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()

# Table 3.1 of the thesis as C++ for arm_ik_test, from the data file the host
# tests read too.
set(CDRA_TABLE_3_1_FILE ${PROJECT_SOURCE_DIR}/tests/data/table_3_1.yaml)
set(CDRA_TABLE_3_1_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/cdra/generated/table_3_1.h)
add_custom_command(
  OUTPUT ${CDRA_TABLE_3_1_HEADER}
  COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/gen_table_3_1_header.py
          ${CDRA_TABLE_3_1_FILE} ${CDRA_TABLE_3_1_HEADER}
  DEPENDS ${CDRA_TABLE_3_1_FILE} ${PROJECT_SOURCE_DIR}/tools/gen_table_3_1_header.py
          ${PROJECT_SOURCE_DIR}/arm/prototype_arm.yaml ${PROJECT_SOURCE_DIR}/arm/arm_file.py
          ${PROJECT_SOURCE_DIR}/tools/cpp_header.py
  COMMENT "Generating Table 3.1 of the thesis")
target_sources(arm_ik_test PRIVATE ${CDRA_TABLE_3_1_HEADER})
target_include_directories(arm_ik_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
