# The test doubles the firmware test suites share (header-only): the
# in-memory HAL (fake_hal.h), frames as hex (can_hex.h) and the vector
# replay steps (vector_steps.h, and vector_steps.py for the generators that
# write them). Included by each suite that links
# cdra_test_hal (tests/firmware/canopen, tests/firmware/app, boards/sim),
# since any of them may be built without the others; defined once.
include_guard(GLOBAL)

add_library(cdra_test_hal INTERFACE)
target_include_directories(cdra_test_hal INTERFACE ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(cdra_test_hal INTERFACE cdra_hal)
