# The Python package talus: the extension talus._talus (pybind11) and the pure-Python files, laid out in
# ${PROJECT_BINARY_DIR}/python/talus so that `PYTHONPATH=build/python python3 -c "import talus"` works from
# the build tree, and installed to ${TALUS_PYTHON_INSTALL_DIR}/talus. Included when TALUS_PYTHON is ON
# (cmake/TalusPython.cmake).
set(TALUS_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "build-tree PYTHONPATH of the talus package")

# NO_EXTRAS: no link-time optimisation (a long link for no measured gain: the stages run in the static
# Talus libraries) and no stripping.
pybind11_add_module(talus_python MODULE NO_EXTRAS
  src/module.cpp src/convert.cpp src/interrupt.cpp src/bind_io.cpp src/bind_blocks.cpp src/bind_engine.cpp
  src/bind_flow.cpp src/bind_app.cpp)
target_link_libraries(talus_python PRIVATE talus_app talus_options)
set_target_properties(talus_python PROPERTIES OUTPUT_NAME _talus LIBRARY_OUTPUT_DIRECTORY ${TALUS_PYTHON_DIR}/talus)

set(TALUS_PYTHON_FILES __init__.py __init__.pyi _keyblock.py py.typed)
foreach(f ${TALUS_PYTHON_FILES})
  configure_file(talus/${f} ${TALUS_PYTHON_DIR}/talus/${f} COPYONLY)
  install(FILES talus/${f} DESTINATION ${TALUS_PYTHON_INSTALL_DIR}/talus)
endforeach()
install(TARGETS talus_python LIBRARY DESTINATION ${TALUS_PYTHON_INSTALL_DIR}/talus)
