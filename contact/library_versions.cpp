#include "contact/library_versions.hpp"

namespace talus::contact {

std::vector<LibraryVersion> library_versions() {
  return {{"FCL", detail::fcl_version()}, {"libccd", detail::ccd_version()}};
}

}  // namespace talus::contact
