# The Python module `pendular` for Debian's python3 (its NumPy and pybind11 are Debian's packages):
# built into build/python (PYTHONPATH=build/python), installed into
# <prefix>/lib/python3/dist-packages next to libpendular.so.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module NumPy REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(pendular_python NO_EXTRAS pendular_module.cpp)  # no LTO: the build stays quiet and quick
set_target_properties(pendular_python PROPERTIES
  OUTPUT_NAME pendular
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(pendular_python PRIVATE pendular_api fmt::fmt pendular_warnings)

set(PENDULAR_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
file(RELATIVE_PATH module_to_lib ${CMAKE_INSTALL_PREFIX}/${PENDULAR_PYTHON_DIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(pendular_python PROPERTIES INSTALL_RPATH "$ORIGIN/${module_to_lib}")
install(TARGETS pendular_python LIBRARY DESTINATION ${PENDULAR_PYTHON_DIR})
