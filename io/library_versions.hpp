#pragma once
/// The libraries io/ is built with (HDF5, toml11, nlohmann_json), for `talus --version`.
#include <vector>

#include "core/library_version.hpp"

namespace talus::io {

std::vector<LibraryVersion> library_versions();

}  // namespace talus::io
