talus_add_test(test_blocks SOURCES test_polyhedron.cpp test_cutter.cpp test_read_blocks.cpp test_domain_surfaces.cpp exact_check.cpp
  LIBS talus_io talus_blocks CGAL::CGAL)
