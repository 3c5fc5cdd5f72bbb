# CGAL stays PRIVATE and inside flow/mesh_cgal.cpp; CHOLMOD (SuiteSparse) inside flow/solver_cholmod.cpp.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
talus_add_layer(flow
  SOURCES network.cpp aperture.cpp graph.cpp mesh_cgal.cpp solver.cpp solver_cholmod.cpp system.cpp flow.cpp
  PUBLIC_DEPS talus_blocks
  PRIVATE_DEPS CGAL::CGAL ${CHOLMOD_LIBRARY})
target_include_directories(talus_flow PRIVATE ${CHOLMOD_INCLUDE_DIR})
