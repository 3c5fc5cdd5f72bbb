#pragma once
/// The libraries contact/ is built with (FCL and libccd, private dependencies), for `talus --version`.
#include <string>
#include <vector>

#include "core/library_version.hpp"

namespace talus::contact {

std::vector<LibraryVersion> library_versions();

namespace detail {
std::string fcl_version();  ///< defined in broad_phase_tree.cpp, the translation unit that includes FCL
std::string ccd_version();  ///< defined in gjk.cpp, the translation unit that includes libccd
}  // namespace detail

}  // namespace talus::contact
