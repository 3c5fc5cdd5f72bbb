talus_add_test(test_flow SOURCES test_network.cpp test_solve.cpp test_verification.cpp test_stability.cpp test_aperture.cpp LIBS talus_flow)
# Runs the flow cases through the CLI: the talus executable must be built first.
talus_add_test(test_flow_cases SOURCES test_flow_cases.cpp LIBS talus_io nlohmann_json::nlohmann_json)
add_dependencies(test_flow_cases talus)
