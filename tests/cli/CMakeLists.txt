# Runs the built `talus` executable (path from $<TARGET_FILE:talus>) on case files and checks exit codes,
# messages and summary.json.
talus_add_test(test_cli SOURCES test_cli.cpp LIBS talus_io nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE TALUS_EXE="$<TARGET_FILE:talus>")
add_dependencies(test_cli talus)
talus_add_test(test_cli_slopes SOURCES test_slopes.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_slopes PRIVATE TALUS_EXE="$<TARGET_FILE:talus>")
add_dependencies(test_cli_slopes talus)
