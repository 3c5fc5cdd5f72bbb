# libFuzzer targets (docs/reliability.md). Needs clang (-fsanitize=fuzzer).
#
# Standalone (what scripts/fuzz.sh does): the whole of Talus is built as a subproject with coverage
# instrumentation plus AddressSanitizer and UndefinedBehaviorSanitizer, so the fuzzer sees the branches
# of the code under test and not only those of the harness:
#   CC=clang-14 CXX=clang++-14 cmake -S fuzz -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g"
# As a subdirectory of the main project (`if(TALUS_FUZZ) add_subdirectory(fuzz) endif()`), configure
# the main project with clang and -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link -DTALUS_SANITIZE=ON.
cmake_minimum_required(VERSION 3.25)

if(NOT TARGET talus_blocks)
  project(TalusFuzz LANGUAGES C CXX)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "fuzz/: libFuzzer needs clang (CC=clang-14 CXX=clang++-14)")
  endif()
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(TALUS_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(TALUS_BUILD_BENCH OFF CACHE BOOL "" FORCE)
  # Every Talus source is instrumented for coverage and checked by ASan/UBSan; UB aborts (no recovery),
  # so libFuzzer reports it as a crash.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. talus_build EXCLUDE_FROM_ALL)
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "fuzz/: skipped, libFuzzer needs clang")
  return()
endif()

# talus_add_fuzzer(name LIBS...) -> fuzz_<name> from fuzz_<name>.cpp, in <build>/fuzz/bin.
function(talus_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bin)
endfunction()

talus_add_fuzzer(case_parser talus_io)
talus_add_fuzzer(polyhedron talus_blocks)
talus_add_fuzzer(cutter talus_blocks)
talus_add_fuzzer(contact talus_contact)
talus_add_fuzzer(flow talus_flow)
add_custom_target(fuzzers DEPENDS fuzz_case_parser fuzz_polyhedron fuzz_cutter fuzz_contact fuzz_flow)
