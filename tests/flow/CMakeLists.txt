talus_add_test(test_flow SOURCES test_network.cpp test_solve.cpp test_verification.cpp test_stability.cpp LIBS talus_flow)
