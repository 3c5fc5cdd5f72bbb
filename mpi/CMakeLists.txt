# MPI (TALUS_MPI only): the environment and Comm over MPI communicators (core/comm.hpp is the interface every
# other layer uses). MPI is PUBLIC: mpi/comm.hpp includes <mpi.h>.
talus_add_layer(mpi SOURCES comm.cpp PUBLIC_DEPS talus_core MPI::MPI_CXX)
target_compile_definitions(talus_mpi PUBLIC TALUS_MPI=1)
