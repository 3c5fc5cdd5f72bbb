talus_add_layer(blocks SOURCES polyhedron.cpp polygon.cpp cgal_geometry.cpp cutter.cpp cut_ranks.cpp generate.cpp domain_surfaces.cpp
  PUBLIC_DEPS talus_core PRIVATE_DEPS CGAL::CGAL)
