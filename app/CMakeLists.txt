talus_add_layer(app
  SOURCES progress.cpp registry.cpp stage_cut.cpp stage_keyblock.cpp stage_mechanics.cpp stage_flow.cpp warnings.cpp
  PUBLIC_DEPS talus_io nlohmann_json::nlohmann_json)
