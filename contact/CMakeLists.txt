# contact/: shapes, broad phase, narrow phase (common plane, libccd GJK/EPA, exact reference).
# CGAL is used only in exact_reference.cpp, FCL only in broad_phase_tree.cpp, libccd only in gjk.cpp; their
# versions reach the CLI through contact::library_versions().
talus_add_layer(contact
  SOURCES shape.cpp settings.cpp narrow_phase.cpp common_plane.cpp common_plane_avx2.cpp manifold_builder.cpp
          sphere_rows.cpp gjk.cpp exact_reference.cpp broad_phase.cpp broad_phase_tree.cpp library_versions.cpp
  PUBLIC_DEPS talus_blocks
  PRIVATE_DEPS fcl PkgConfig::CCD CGAL::CGAL)
set_source_files_properties(gjk.cpp PROPERTIES COMPILE_DEFINITIONS TALUS_CCD_VERSION="${CCD_VERSION}")
