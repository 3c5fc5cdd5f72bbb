talus_add_layer(app
  SOURCES progress.cpp registry.cpp stage_cut.cpp stage_keyblock.cpp stage_mechanics.cpp stage_flow.cpp
          coupling_joints.cpp stage_coupling.cpp warnings.cpp
  PUBLIC_DEPS talus_io nlohmann_json::nlohmann_json)
