# results.xdmf in ParaView: for a cut case and a mechanics case, `talus` writes the results (a fixture), then
# tests/paraview/check_results.py, under pvbatch on a private Xvfb display (scripts/with-display.sh), checks the counts and every array against
# summary.json and renders a PNG with scripts/render.py. On when pvbatch and Xvfb are found
# (TALUS_PARAVIEW_TESTS, cmake/TalusPython.cmake). A flow case (issue 24) and a sphere case (issue 26) are
# added here as a line each once those stages write results.
if(NOT TALUS_PARAVIEW_TESTS)
  return()
endif()
set(_out ${CMAKE_CURRENT_BINARY_DIR})
# name, talus command and case, colour, camera
set(_talus_paraview_cases
  "cut|cut|cases/default.toml|joint_set|iso"
  "mechanics|run|cases/slope_planar.toml|displacement|iso")
foreach(entry ${_talus_paraview_cases})
  string(REPLACE "|" ";" f "${entry}")
  list(GET f 0 name)
  list(GET f 1 command)
  list(GET f 2 case)
  list(GET f 3 color)
  list(GET f 4 camera)
  add_test(NAME paraview.${name}.results
    COMMAND $<TARGET_FILE:talus> ${command} ${PROJECT_SOURCE_DIR}/${case} --quiet --threads 1 --out ${_out}/${name})
  set_tests_properties(paraview.${name}.results PROPERTIES FIXTURES_SETUP paraview_${name} TIMEOUT 300)
  add_test(NAME paraview.${name}
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/with-display.sh ${TALUS_PVBATCH} ${CMAKE_CURRENT_SOURCE_DIR}/check_results.py ${_out}/${name}
            ${_out}/${name}.png --color ${color} --camera ${camera})
  set_tests_properties(paraview.${name} PROPERTIES FIXTURES_REQUIRED paraview_${name} TIMEOUT 300)
endforeach()
# The user-facing script: a bad colour is a clear error (exit 2) naming the arrays the file has.
add_test(NAME paraview.render_unknown_array
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/with-display.sh ${TALUS_PVBATCH} ${PROJECT_SOURCE_DIR}/scripts/render.py ${_out}/cut/results.xdmf
          -o ${_out}/none.png --color head)
set_tests_properties(paraview.render_unknown_array PROPERTIES FIXTURES_REQUIRED paraview_cut TIMEOUT 300
  PASS_REGULAR_EXPRESSION "has no cell array 'head' at t = 0 s; it has: block, block_volume, fracture")
