#include "flow/aperture.hpp"

#include <cmath>
#include <string>
#include <unordered_map>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace talus::flow {

double hydraulic_aperture(double b, const ApertureSettings& s) {
  if (s.hydraulic == "factor") return s.factor * b;
  if (s.hydraulic == "barton") {
    const double um = b * 1e6;
    return std::min(b, um * um / std::pow(s.jrc, 2.5) * 1e-6);
  }
  return b;
}

Apertures assign_apertures(const Network& net, const std::vector<blocks::Fracture>& source, const ApertureSettings& s,
                           std::uint64_t seed) {
  const std::size_t n = net.fractures.size();
  Apertures a;
  a.mechanical.resize(n);
  std::vector<double> by_source(source.size());
  for (std::size_t i = 0; i < source.size(); ++i) by_source[i] = source[i].aperture;
  if (s.model == "constant") {
    std::fill(by_source.begin(), by_source.end(), s.value);
  } else if (s.model == "lognormal") {
    Rng rng = Rng::derived(seed, 5000);
    const double s2 = std::log(1.0 + s.sd * s.sd / (s.mean * s.mean)), mu = std::log(s.mean) - 0.5 * s2;
    for (double& b : by_source) b = std::exp(rng.normal(mu, std::sqrt(s2)));
  } else if (s.model == "csv") {
    for (const ApertureSettings::Row& r : s.rows) {
      if (r.fracture < 0 || std::size_t(r.fracture) >= source.size())
        throw InputError(s.file, r.line, "fracture",
                         "fracture " + std::to_string(r.fracture) + " does not exist: the model has " +
                             std::to_string(source.size()) + " fractures, numbered from 0");
      by_source[r.fracture] = r.aperture;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const NetworkFracture& f = net.fractures[i];
    double b = by_source.at(f.source);
    if (s.model == "size") b = s.coefficient * std::pow(f.radius, s.exponent);
    a.mechanical[i] = b;
  }
  a.hydraulic.resize(n);
  for (std::size_t i = 0; i < n; ++i) a.hydraulic[i] = hydraulic_aperture(a.mechanical[i], s);
  return a;
}

}  // namespace talus::flow
