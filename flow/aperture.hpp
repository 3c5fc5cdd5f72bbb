#pragma once
/// Apertures of the fractures of a network, kept apart from its geometry so that a network (and its
/// discretisation and matrix pattern) is built once and solved again with new apertures.
#include <cstdint>
#include <vector>

#include "flow/network.hpp"

namespace talus::flow {

/// Per network fracture (index into Network::fractures) [m].
struct Apertures {
  std::vector<double> mechanical;
  std::vector<double> hydraulic;  ///< the one the cubic law uses
};

/// Applies `s` to every fracture of `net`. `source`: the fractures the network was built from (their
/// `aperture`). Random models draw from `seed` (one value per source fracture, shared by its patches).
/// Throws InputError for a CSV row naming a fracture the model does not have, or a non-positive value.
Apertures assign_apertures(const Network& net, const std::vector<blocks::Fracture>& source, const ApertureSettings& s,
                           std::uint64_t seed);

/// Hydraulic aperture from a mechanical one by rule `s.hydraulic` [m]. "barton": Barton, Bandis and
/// Bakhtar (1985), b_h = b^2 / JRC^2.5 with both in micrometres, never above b.
double hydraulic_aperture(double mechanical, const ApertureSettings& s);

}  // namespace talus::flow
