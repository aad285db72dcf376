# The Python package `gammarl` (docs/python.md): the extension gammarl._gammarl (pybind11) and
# the pure-Python layer, assembled in build/python/gammarl so that PYTHONPATH=build/python
# imports it. Built when pybind11 and Python's headers are found (scripts/setup.sh installs
# pybind11-dev, python3-dev, python3-numpy, python3-pytest).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter: the one apt's numpy and pytest belong to (not a pyenv in PATH).
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "gammarl: no pybind11: the Python package is not built")
  return()
endif()
message(STATUS "gammarl: the Python package, for ${Python_EXECUTABLE} (${Python_VERSION})")

pybind11_add_module(_gammarl module.cpp python_env.cpp)
target_compile_options(_gammarl PRIVATE ${GAMMARL_WARNINGS})
target_link_libraries(_gammarl PRIVATE gammarl_nn gammarl_core)
set(GAMMARL_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/gammarl)
set_target_properties(_gammarl PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GAMMARL_PYTHON_DIR})
file(GLOB GAMMARL_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gammarl/*.py)
# At every build (not only when _gammarl relinks): an edited .py reaches the build's package.
add_custom_target(gammarl_python_sources ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GAMMARL_PYTHON_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${GAMMARL_PY_SOURCES} ${GAMMARL_PYTHON_DIR}
  COMMENT "the gammarl Python package in ${GAMMARL_PYTHON_DIR}")
add_dependencies(gammarl_python_sources _gammarl)
set(GAMMARL_PYTHON_PATH ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
set(GAMMARL_PYTHON ${Python_EXECUTABLE} PARENT_SCOPE)
