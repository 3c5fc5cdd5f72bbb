#include "io/library_versions.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <toml.hpp>

#include "io/hdf5.hpp"

namespace talus::io {

std::vector<LibraryVersion> library_versions() {
  const auto dotted = [](int major, int minor, int patch) {
    return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
  };
  return {
      {"HDF5", hdf5_version()},
      {"toml11", dotted(TOML11_VERSION_MAJOR, TOML11_VERSION_MINOR, TOML11_VERSION_PATCH)},
      {"nlohmann_json", dotted(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)}};
}

}  // namespace talus::io
