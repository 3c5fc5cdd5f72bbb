# talus_add_bench(name SOURCES... LIBS...) -> Google Benchmark executable in build/bin.
function(talus_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
endfunction()
# tests/support/: the scene builders the tests and the benchmarks share.
include_directories(${PROJECT_SOURCE_DIR}/tests)
foreach(d core blocks joints contact engine keyblock flow io app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
