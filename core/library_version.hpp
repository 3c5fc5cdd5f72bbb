#pragma once
/// Name and version of a library a layer is built with, for `talus --version`. Each layer reports the
/// libraries it uses through its own `library_versions()` (blocks/, contact/, io/), so that no layer above
/// it includes a private dependency's headers (docs/architecture.md).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace talus {

struct LibraryVersion {
  std::string name;     ///< e.g. "Eigen"
  std::string version;  ///< e.g. "3.4.0"
};

/// The libraries of core/: Eigen (header-only, a public dependency of every layer).
inline std::vector<LibraryVersion> core_library_versions() {
  return {{"Eigen",
           std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
               std::to_string(EIGEN_MINOR_VERSION)}};
}

}  // namespace talus
