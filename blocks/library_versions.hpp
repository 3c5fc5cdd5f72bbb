#pragma once
/// The libraries blocks/ is built with (CGAL, a private dependency), for `talus --version`.
#include <vector>

#include "core/library_version.hpp"

namespace talus::blocks {

std::vector<LibraryVersion> library_versions();

}  // namespace talus::blocks
