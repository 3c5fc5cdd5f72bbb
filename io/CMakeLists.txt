# HDF5 stays PRIVATE: only io/hdf5.cpp includes <hdf5.h>; no io header does.
talus_add_layer(io
  SOURCES case_reader.cpp case.cpp read_blocks.cpp read_mechanics.cpp read_keyblock.cpp read_flow.cpp
          atomic_file.cpp summary.cpp csv.cpp chart.cpp hdf5.cpp results.cpp checkpoint.cpp flow_output.cpp
          library_versions.cpp
  PUBLIC_DEPS talus_engine talus_keyblock talus_flow toml11::toml11 nlohmann_json::nlohmann_json
  PRIVATE_DEPS hdf5::hdf5)
