talus_add_layer(engine SOURCES world.cpp contacts.cpp coulomb_kernel.cpp scene.cpp run.cpp PUBLIC_DEPS talus_contact OpenMP::OpenMP_CXX)
