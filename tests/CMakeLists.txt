include(GoogleTest)
# talus_add_test(name SOURCES... LIBS...) -> one gtest executable, tests discovered into CTest.
function(talus_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})  # tests/support/
  # GCC 12 reports false -Wmaybe-uninitialized inside libstdc++ (std::regex's std::function) when the
  # sanitizers are on; the library code is unaffected, so the warning is relaxed for tests only.
  if(TALUS_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${name} PRIVATE -Wno-maybe-uninitialized)
  endif()
  target_compile_definitions(${name} PRIVATE TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TALUS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # ctest -j2 runs two tests at once, each with an OpenMP thread per core. With libgomp's default wait policy
  # a step's barriers then wait for descheduled threads: two such runs took 24 s each instead of 0.8 s;
  # with OMP_WAIT_POLICY=active 2.3 s (docs/performance/engine.md, "Several runs on the same cores").
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=active")
endfunction()
foreach(d core blocks joints contact engine keyblock flow io app cli reliability python paraview)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
