# CGAL stays PRIVATE and inside flow/mesh_cgal.cpp; CHOLMOD (SuiteSparse) inside flow/solver_cholmod.cpp.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
talus_add_layer(flow
  SOURCES network.cpp aperture.cpp block_faces.cpp coupling.cpp graph.cpp mesh_cgal.cpp solver.cpp solver_cholmod.cpp system.cpp flow.cpp
  PUBLIC_DEPS talus_blocks
  PRIVATE_DEPS CGAL::CGAL ${CHOLMOD_LIBRARY})
target_include_directories(talus_flow PRIVATE ${CHOLMOD_INCLUDE_DIR})
# PETSc (TALUS_PETSC) inside flow/solver_petsc.cpp.
if(TALUS_PETSC)
  target_sources(talus_flow PRIVATE solver_petsc.cpp)
  target_link_libraries(talus_flow PRIVATE PkgConfig::PETSC talus_mpi)
  target_compile_definitions(talus_flow PRIVATE TALUS_PETSC=1)
endif()
