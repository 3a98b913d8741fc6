# The Python interpreter of the code generators. They need the packages
# `make setup` installs into the checkout's virtual environment (.venv), so
# that environment's interpreter is used unless -DPython3_EXECUTABLE says
# otherwise (the Makefile passes it).
# Usage: include(cmake/cdra_python.cmake) with CDRA_ROOT the repository root.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS ${CDRA_ROOT}/.venv/bin/python)
  set(Python3_EXECUTABLE ${CDRA_ROOT}/.venv/bin/python)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
