talus_add_test(test_blocks SOURCES test_polyhedron.cpp test_cutter.cpp test_cut_ranks.cpp test_domain_surfaces.cpp exact_check.cpp LIBS talus_blocks CGAL::CGAL)
