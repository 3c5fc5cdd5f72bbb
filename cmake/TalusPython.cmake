# The Python module `talus` (python/) and the tests that need Python or ParaView (tests/python/,
# tests/paraview/). Included from the top-level CMakeLists.txt.
#
# Interpreter: Python3_EXECUTABLE if given, else the first of `python3` on PATH and /usr/bin/python3 that
# imports numpy (a pyenv or venv interpreter first on PATH often has no numpy; Debian's has it from
# python3-numpy). The module is built for that interpreter and its tests run with it.
#
# TALUS_PYTHON (default: ON where pybind11 and such an interpreter are found, OFF in sanitizer builds,
# where the module would need the sanitizer runtime preloaded into Python).
# TALUS_PARAVIEW_TESTS (default: ON where pvbatch and Xvfb are found; they run under
# scripts/with-display.sh).

if(NOT Python3_EXECUTABLE)
  find_program(_talus_path_python python3 NO_CACHE)
  foreach(candidate ${_talus_path_python} /usr/bin/python3)
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "Python interpreter of the talus module and its tests")
        break()
      endif()
    endif()
  endforeach()
endif()

set(_talus_python_default OFF)
if(Python3_EXECUTABLE AND NOT TALUS_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
    if(pybind11_FOUND)
      set(_talus_python_default ON)
    endif()
  endif()
endif()
option(TALUS_PYTHON "Build the Python module talus (pybind11; on where pybind11 and Python with numpy are found)"
  ${_talus_python_default})
if(TALUS_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "TALUS_PYTHON is ON but pybind11 or a Python 3 interpreter with numpy was not found "
    "(Debian: pybind11-dev python3-pybind11 python3-numpy python3-dev; or set Python3_EXECUTABLE)")
endif()

find_program(TALUS_PVBATCH pvbatch)
find_program(TALUS_XVFB Xvfb)
set(_talus_paraview_default OFF)
if(TALUS_PVBATCH AND TALUS_XVFB AND NOT TALUS_SANITIZE)
  set(_talus_paraview_default ON)
endif()
option(TALUS_PARAVIEW_TESTS "Test results.xdmf in ParaView (pvbatch on an Xvfb display)" ${_talus_paraview_default})

if(TALUS_PYTHON)
  message(STATUS "Talus: Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")
  set(TALUS_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the talus package, relative to the prefix (add it to PYTHONPATH)")
  add_subdirectory(python)
endif()
