# The DBC of the cdra bus, generated from the object dictionary (protocol/README.md):
# ${CMAKE_BINARY_DIR}/protocol/cdra.dbc, for `python -m cantools decode`. The
# generators of protocol/ run as modules of the package cdra_protocol (this
# folder), installed in the build's interpreter (cmake/cdra_python.cmake).
set(CDRA_DBC ${CMAKE_BINARY_DIR}/protocol/cdra.dbc)
add_custom_command(
  OUTPUT ${CDRA_DBC}
  COMMAND ${Python3_EXECUTABLE} -m cdra_protocol.gen_dbc --out ${CDRA_DBC}
  DEPENDS gen_dbc.py od_model.py cdra.eds errors.yaml
          ${PROJECT_SOURCE_DIR}/arm/roster.yaml ${PROJECT_SOURCE_DIR}/arm/roster.py
  COMMENT "Generating the DBC of the cdra bus from cdra.eds"
  VERBATIM)
add_custom_target(cdra_dbc ALL DEPENDS ${CDRA_DBC})
