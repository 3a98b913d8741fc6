# The rule that turns the default arm file (arm/prototype_arm.yaml) into C++
# (tools/gen_arm_header.py -> cdra/generated/prototype_arm.h under
# ${CMAKE_BINARY_DIR}/generated), shared by the main build (firmware/) and the
# bench project (bench/), so both read the arm through the same generator. The
# generator imports the arm package (cdra_arm, arm/): the interpreter must be
# one it is installed in (cmake/cdra_python.cmake: the checkout's .venv).
# Sets CDRA_ARM_HEADER (the header) and CDRA_GENERATED_DIR (its include dir).
include_guard(GLOBAL)

function(cdra_arm_header root)
  set(arm_file ${root}/arm/prototype_arm.yaml)
  set(generated ${CMAKE_BINARY_DIR}/generated)
  set(header ${generated}/cdra/generated/prototype_arm.h)
  add_custom_command(
    OUTPUT ${header}
    COMMAND Python3::Interpreter ${root}/tools/gen_arm_header.py
            ${arm_file} ${header} PrototypeArm
    DEPENDS ${arm_file} ${root}/tools/gen_arm_header.py
            ${root}/arm/arm_file.py ${root}/tools/cpp_header.py
    COMMENT "Generating the default arm geometry")
  set(CDRA_ARM_HEADER ${header} PARENT_SCOPE)
  set(CDRA_GENERATED_DIR ${generated} PARENT_SCOPE)
endfunction()
