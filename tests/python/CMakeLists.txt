# pytest suites of the Python module, one CTest test per file, run with the interpreter the module is built
# for. Not built without TALUS_PYTHON (cmake/TalusPython.cmake).
if(NOT TALUS_PYTHON)
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, h5py" RESULT_VARIABLE _talus_pytest OUTPUT_QUIET ERROR_QUIET)
if(NOT _talus_pytest EQUAL 0)
  message(WARNING "Talus: ${Python3_EXECUTABLE} has no pytest or h5py (Debian: python3-pytest python3-h5py): "
    "the Python tests are not registered")
  return()
endif()
file(GLOB _talus_py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t ${_talus_py_tests})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t} --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp_${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # OMP_WAIT_POLICY=active: see tests/CMakeLists.txt (two OpenMP runs at once on two cores).
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${TALUS_PYTHON_DIR};TALUS_SOURCE_DIR=${PROJECT_SOURCE_DIR};TALUS_EXE=$<TARGET_FILE:talus>;OMP_WAIT_POLICY=active")
endforeach()
# The Python examples double as tests (each asserts what it shows), in their quick form.
foreach(example friction_sweep dfn_seed_sweep)
  add_test(NAME python.example.${example}
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${example}.py --quick
            --out ${CMAKE_CURRENT_BINARY_DIR}/example_${example})
  set_tests_properties(python.example.${example} PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${TALUS_PYTHON_DIR};OMP_WAIT_POLICY=active")
endforeach()
