talus_add_test(test_flow SOURCES test_network.cpp test_solve.cpp test_verification.cpp LIBS talus_flow)
