# The Python package `rootless` (python/rootless): pure Python over a shared
# librootless with cffi in ABI mode, so nothing here is compiled against
# Python. Built into build/python (PYTHONPATH=build/python), installed by
# `cmake --install` into ROOTLESS_PYTHON_INSTALL_DIR. The shared library
# lives inside the package only: C consumers keep linking the static
# librootless.a (tests/cli/test_install.sh) and nothing else changes for them.

# a python3 that has cffi and numpy: the one on PATH, else Debian's
set(_candidates)
find_program(_rr_python_path NAMES python3 NO_CACHE)
foreach(p ${ROOTLESS_PYTHON_EXECUTABLE} ${_rr_python_path} /usr/bin/python3)
  if(p AND EXISTS "${p}")
    list(APPEND _candidates "${p}")
  endif()
endforeach()
list(REMOVE_DUPLICATES _candidates)
set(_python "")
foreach(p ${_candidates})
  execute_process(COMMAND "${p}" -c "import cffi, numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    set(_python "${p}")
    break()
  endif()
endforeach()
if(NOT _python)
  if(ROOTLESS_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "ROOTLESS_PYTHON=ON: no python3 with cffi and numpy (tried: ${_candidates}); "
      "scripts/install-deps.sh installs python3-cffi and python3-numpy")
  endif()
  message(STATUS "Python package: skipped (no python3 with cffi and numpy; tried: ${_candidates})")
  return()
endif()
set(ROOTLESS_PYTHON_EXECUTABLE "${_python}" CACHE FILEPATH "python3 for the rootless package and its tests" FORCE)
execute_process(COMMAND "${_python}" -c
  "import sys; d = 'dist' if any(p.endswith('dist-packages') for p in sys.path) else 'site'; print(f'lib/python{sys.version_info[0]}.{sys.version_info[1]}/{d}-packages')"
  OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(ROOTLESS_PYTHON_INSTALL_DIR "${_site}" CACHE STRING
  "where `cmake --install` puts the Python package, relative to the prefix")
message(STATUS "Python package: ${_python}, installed into <prefix>/${ROOTLESS_PYTHON_INSTALL_DIR}")

# the shared library: the static library's sources, built a second time as
# position-independent code (the static library itself is unchanged)
get_target_property(_sources rootless SOURCES)
list(TRANSFORM _sources PREPEND "${PROJECT_SOURCE_DIR}/")
add_library(rootless_shared SHARED ${_sources})
target_include_directories(rootless_shared PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(rootless_shared PRIVATE ${ROOTLESS_WARNINGS})
target_compile_definitions(rootless_shared PRIVATE ROOTLESS_VERSION="${PROJECT_VERSION}")
target_link_libraries(rootless_shared PRIVATE
  SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
  SUNDIALS::sunlinsoldense_shared PkgConfig::FYAML PkgConfig::IPOPT PkgConfig::CJSON
  PkgConfig::SQLITE3 PkgConfig::NLOPT OpenMP::OpenMP_C m)
set(ROOTLESS_PYTHON_DIR "${CMAKE_BINARY_DIR}/python" CACHE INTERNAL "")
set_target_properties(rootless_shared PROPERTIES OUTPUT_NAME rootless
  LIBRARY_OUTPUT_DIRECTORY "${ROOTLESS_PYTHON_DIR}/rootless")

# the package's Python files, copied into the build tree (configure_file
# re-runs CMake when one changes)
file(GLOB _py RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/rootless" CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/rootless/*.py")
foreach(f ${_py})
  configure_file(rootless/${f} "${ROOTLESS_PYTHON_DIR}/rootless/${f}" COPYONLY)
  install(FILES rootless/${f} DESTINATION "${ROOTLESS_PYTHON_INSTALL_DIR}/rootless")
endforeach()
install(TARGETS rootless_shared LIBRARY DESTINATION "${ROOTLESS_PYTHON_INSTALL_DIR}/rootless")

# the tests (pytest, tests/python), with the package from the build tree
if(ROOTLESS_TESTS)
  execute_process(COMMAND "${_python}" -c "import pytest" RESULT_VARIABLE _pytest OUTPUT_QUIET ERROR_QUIET)
  if(NOT _pytest EQUAL 0)
    message(STATUS "Python package: no pytest for ${_python}; test_python not added (python3-pytest)")
    return()
  endif()
  add_executable(py_layout ${PROJECT_SOURCE_DIR}/tests/python/layout.c)
  target_link_libraries(py_layout PRIVATE rootless)
  target_compile_options(py_layout PRIVATE ${ROOTLESS_WARNINGS})
  add_test(NAME test_python COMMAND "${_python}" -m pytest -q -p no:cacheprovider
    ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(test_python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${ROOTLESS_PYTHON_DIR};ROOTLESS_SOURCE_DIR=${PROJECT_SOURCE_DIR};ROOTLESS_BIN=$<TARGET_FILE:rootless_cli>;ROOTLESS_LAYOUT=$<TARGET_FILE:py_layout>;MPLBACKEND=Agg;ROOTLESS_BUILD_DIR=${CMAKE_BINARY_DIR};ROOTLESS_PYTHON_INSTALL_DIR=${ROOTLESS_PYTHON_INSTALL_DIR}")
endif()
