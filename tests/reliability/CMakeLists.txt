# Reliability: the bad-input table (runs the built `talus` on hostile cases, unwritable folders and full
# disks) and regression tests for every fuzzer finding. docs/reliability.md.
talus_add_test(test_reliability SOURCES test_bad_input.cpp test_flow_bad_input.cpp test_fuzz_regressions.cpp LIBS talus_app nlohmann_json::nlohmann_json)
target_compile_definitions(test_reliability PRIVATE TALUS_EXE="$<TARGET_FILE:talus>"
                                                    TALUS_REPO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
# The fuzz targets are header code (fuzz/*.hpp) so that this test replays exactly what libFuzzer runs.
target_include_directories(test_reliability PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../fuzz)
add_dependencies(test_reliability talus)
# Checkpoint / restart and stop signals end to end (runs the built `talus`).
talus_add_test(test_checkpoint SOURCES test_checkpoint.cpp LIBS talus_io nlohmann_json::nlohmann_json)
target_compile_definitions(test_checkpoint PRIVATE TALUS_EXE="$<TARGET_FILE:talus>")
target_include_directories(test_checkpoint PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(test_checkpoint talus)
