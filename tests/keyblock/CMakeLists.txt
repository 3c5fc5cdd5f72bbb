talus_add_test(test_keyblock SOURCES test_block_theory.cpp test_tunnel.cpp test_screen.cpp test_engineering.cpp LIBS talus_keyblock)
talus_add_test(test_keyblock_input SOURCES test_keyblock_input.cpp LIBS talus_io)
# Runs the example cases through the CLI: the talus executable must be built first.
talus_add_test(test_keyblock_cases SOURCES test_keyblock_cases.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_keyblock_cases talus)
# The key-block FS against the DEM (engine/): tests may link a higher layer than the one they test.
talus_add_test(test_keyblock_dem SOURCES test_keyblock_dem.cpp LIBS talus_keyblock talus_engine)
