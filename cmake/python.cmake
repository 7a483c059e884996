# The Python module (docs/PYTHON.md): the package fragsim, a pure-Python layer
# (python/fragsim/__init__.py) over the pybind11 extension fragsim._core
# (python/src/module.cpp), which links the engine's static layer libraries.
#
# Included at the end of the top-level CMakeLists.txt, after the library targets.
# The build tree holds an importable package:
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import fragsim"
# and `cmake --install` puts it into ${FRAGSIM_PYTHON_INSTALL_DIR} under the prefix.
#
# The interpreter is Debian's /usr/bin/python3 by default (its numpy, pandas, pytest and
# matplotlib packages are the ones the tests use); give -DPython3_EXECUTABLE=... for another
# (pyenv, conda: it needs numpy, and its headers). The package records the interpreter in
# _build.py and names it when another one fails to import it; -DPython3_EXECUTABLE=... given
# to an existing build tree replaces the previous interpreter (tests/python/test_import.py).

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the fragsim module")
endif()
# Another interpreter given to an existing build tree: FindPython3 would keep the headers and
# libraries it found for the previous one (its _Python3_* cache entries); forget them.
if(DEFINED _FRAGSIM_PYTHON_OF_CACHE AND NOT "${_FRAGSIM_PYTHON_OF_CACHE}" STREQUAL "${Python3_EXECUTABLE}")
  get_cmake_property(_fragsim_cache_vars CACHE_VARIABLES)
  foreach(v IN LISTS _fragsim_cache_vars)
    if(v MATCHES "^_Python3_")
      unset(${v} CACHE)
    endif()
  endforeach()
  message(STATUS "fragsim: the Python interpreter changed from ${_FRAGSIM_PYTHON_OF_CACHE}: finding its headers again")
endif()
set(_FRAGSIM_PYTHON_OF_CACHE "${Python3_EXECUTABLE}" CACHE INTERNAL "the interpreter the _Python3_* entries are of")
find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
# Off by default in sanitizer and fuzz builds: an extension built with -fsanitize cannot
# be imported by an interpreter that was not (it would need LD_PRELOAD of the runtime).
set(_fragsim_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND AND NOT FRAGSIM_SANITIZE AND NOT FRAGSIM_FUZZ)
  set(_fragsim_python_default ON)
endif()
option(FRAGSIM_PYTHON "Build the Python module fragsim (pybind11)" ${_fragsim_python_default})

if(NOT FRAGSIM_PYTHON)
  if(FRAGSIM_SANITIZE OR FRAGSIM_FUZZ)
    message(STATUS "fragsim: no Python module in a sanitizer or fuzz build (-DFRAGSIM_PYTHON=ON to force it)")
  elseif(NOT _fragsim_python_default)
    message(STATUS "fragsim: built WITHOUT the Python module: it needs pybind11 and Python 3 with its headers "
                   "(install pybind11-dev python3-dev python3-numpy python3-pandas)")
  else()
    message(STATUS "fragsim: the Python module is off (FRAGSIM_PYTHON=OFF)")
  endif()
  return()
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "FRAGSIM_PYTHON=ON needs pybind11 and Python 3 with its headers: install pybind11-dev and "
                      "python3-dev, or configure with -DFRAGSIM_PYTHON=OFF")
endif()
message(STATUS "fragsim: Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

# A shared object can only hold position-independent code: every static layer library
# the module links is compiled with -fPIC (the command line, the tests and the
# benchmarks link the same objects; measured cost on the hot loop in docs/PYTHON.md).
# -fno-semantic-interposition keeps the compiler free to inline and call directly
# within the library, as without -fPIC (nothing in it is meant to be interposed).
function(_fragsim_pic target)
  get_target_property(type ${target} TYPE)
  get_target_property(done ${target} _FRAGSIM_PIC_DONE)
  if(done)
    return()
  endif()
  set_target_properties(${target} PROPERTIES _FRAGSIM_PIC_DONE TRUE)
  if(type STREQUAL "STATIC_LIBRARY")
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
    get_target_property(libs ${target} LINK_LIBRARIES)
  else()
    get_target_property(libs ${target} INTERFACE_LINK_LIBRARIES)
  endif()
  foreach(lib IN LISTS libs)
    if(lib MATCHES "^fragsim_" AND TARGET ${lib})
      _fragsim_pic(${lib})
    endif()
  endforeach()
endfunction()
_fragsim_pic(fragsim_lib)

set(FRAGSIM_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/fragsim)
# NO_EXTRAS: no link-time optimisation of the one file (the libraries are not LTO objects).
pybind11_add_module(fragsim_python MODULE NO_EXTRAS ${CMAKE_SOURCE_DIR}/python/src/module.cpp)
set_target_properties(fragsim_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${FRAGSIM_PYTHON_PACKAGE_DIR})
target_link_libraries(fragsim_python PRIVATE fragsim_lib)
# Export PyInit__core alone: the engine's symbols (from the static libraries) stay inside
# the module and cannot clash with another extension's.
target_link_options(fragsim_python PRIVATE LINKER:--exclude-libs,ALL)

# The pure-Python part, copied beside the extension at build time (edits to it are
# picked up by the next build).
file(GLOB FRAGSIM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/fragsim/*.py)
set(_fragsim_python_copies "")
foreach(src IN LISTS FRAGSIM_PYTHON_SOURCES)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${FRAGSIM_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${FRAGSIM_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${src} COMMENT "Copying python/fragsim/${name}")
  list(APPEND _fragsim_python_copies ${FRAGSIM_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(fragsim_python_files ALL DEPENDS ${_fragsim_python_copies})
add_dependencies(fragsim_python fragsim_python_files)
# What the package says when an interpreter it was not built for imports it (another version,
# or one without numpy: pyenv, conda): the interpreter of this build and the extension's name.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.prefix)"
  OUTPUT_VARIABLE _fragsim_python_prefix OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
file(GENERATE OUTPUT ${FRAGSIM_PYTHON_PACKAGE_DIR}/_build.py CONTENT
"# Written by cmake/python.cmake: the interpreter this build of the module is for.
PYTHON = \"${Python3_EXECUTABLE}\"
PYTHON_PREFIX = \"${_fragsim_python_prefix}\"
PYTHON_VERSION = \"${Python3_VERSION}\"
EXTENSION = \"$<TARGET_FILE_NAME:fragsim_python>\"
")

# Installed as <prefix>/lib/python3/dist-packages/fragsim (Debian's place for packages of
# every Python 3; give -DFRAGSIM_PYTHON_INSTALL_DIR=... for a versioned site-packages).
set(FRAGSIM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the Python package fragsim, relative to the prefix")
install(TARGETS fragsim_python LIBRARY DESTINATION ${FRAGSIM_PYTHON_INSTALL_DIR}/fragsim COMPONENT python)
install(FILES ${FRAGSIM_PYTHON_SOURCES} ${FRAGSIM_PYTHON_PACKAGE_DIR}/_build.py
        DESTINATION ${FRAGSIM_PYTHON_INSTALL_DIR}/fragsim COMPONENT python)

# The pytest suite (tests/python/), run by ctest against the build tree's package and
# command line. Needs pytest, numpy and pandas for ${Python3_EXECUTABLE}.
if(FRAGSIM_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy, pandas"
    RESULT_VARIABLE _fragsim_pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(_fragsim_pytest_missing)
    message(STATUS "fragsim: ${Python3_EXECUTABLE} lacks pytest, numpy or pandas: ctest will report Python.pytest "
                   "as failed (install python3-pytest python3-numpy python3-pandas)")
  endif()
  add_test(NAME Python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(Python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FRAGSIM_BINARY=$<TARGET_FILE:fragsim>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300)
endif()
