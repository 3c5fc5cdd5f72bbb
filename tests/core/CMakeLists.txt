talus_add_test(test_core SOURCES test_huge_pages.cpp test_simd.cpp LIBS talus::core)
