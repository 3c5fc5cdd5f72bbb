# results.xdmf in ParaView: for a cut case, a mechanics case and flow cases, `talus` writes the results (a
# fixture), then tests/paraview/check_results.py, under pvbatch on a private Xvfb display
# (scripts/with-display.sh), checks the counts and every array against summary.json and renders a PNG with
# scripts/render.py. On when pvbatch and Xvfb are found (TALUS_PARAVIEW_TESTS, cmake/TalusPython.cmake). A
# sphere case (issue 26) is added here as one more line once that mode writes results.
if(NOT TALUS_PARAVIEW_TESTS)
  return()
endif()
set(_out ${CMAKE_CURRENT_BINARY_DIR})
# name, talus command and case, colour, camera, more talus arguments (separated by ^; - for none)
set(_talus_paraview_cases
  "cut|cut|cases/default.toml|joint_set|iso|-"
  "mechanics|run|cases/slope_planar.toml|displacement|iso|-"
  "flow_mesh|flow|cases/flow/dfn_heads.toml|head|iso|-"
  "flow_graph|flow|cases/flow/dfn_heads.toml|flux|iso|--set^flow.discretisation='graph'"
  "flow_tensor|flow|cases/flow/snow_three_sets.toml|velocity|iso|-"
  "cut_flow|run|cases/flow/snow_three_sets.toml|joint_set|iso|--set^case.stages=['cut','flow']")
foreach(entry ${_talus_paraview_cases})
  string(REPLACE "|" ";" f "${entry}")
  list(GET f 0 name)
  list(GET f 1 command)
  list(GET f 2 case)
  list(GET f 3 color)
  list(GET f 4 camera)
  list(GET f 5 extra)
  if(extra STREQUAL "-")
    set(extra "")
  endif()
  string(REPLACE "^" ";" extra "${extra}")
  add_test(NAME paraview.${name}.results
    COMMAND $<TARGET_FILE:talus> ${command} ${PROJECT_SOURCE_DIR}/${case} --quiet --threads 1 --out ${_out}/${name} ${extra})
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
# A flow file coloured by an array it lacks: the error names its node and cell arrays.
add_test(NAME paraview.render_flow_unknown_array
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/with-display.sh ${TALUS_PVBATCH} ${PROJECT_SOURCE_DIR}/scripts/render.py ${_out}/flow_tensor/results.xdmf
          -o ${_out}/none_flow.png --color head)
set_tests_properties(paraview.render_flow_unknown_array PROPERTIES FIXTURES_REQUIRED paraview_flow_tensor TIMEOUT 300
  PASS_REGULAR_EXPRESSION "has no node or cell array 'head' at t = 0 s; it has: aperture, flux, fracture, transmissivity, velocity, head_gradient_x")
