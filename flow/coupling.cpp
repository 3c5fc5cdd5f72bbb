#include "flow/coupling.hpp"

#include <algorithm>

#include "flow/aperture.hpp"

namespace talus::flow {

PairState pair_state(std::span<const SubContactState> s, double opening, double in_situ_closure) {
  PairState p;
  p.sub_contacts = int(s.size());
  if (s.empty()) {
    p.closure = in_situ_closure - opening;
    return p;
  }
  double area = 0.0;
  for (const SubContactState& c : s) area += std::max(c.area, 0.0);
  for (const SubContactState& c : s) {
    const double w = area > 0 ? std::max(c.area, 0.0) / area : 1.0 / double(s.size());
    p.closure += w * c.closure;
    p.dilation += w * c.dilation;
    p.slipping += c.slipping ? 1 : 0;
  }
  return p;
}

ElementApertures element_apertures(const FaceMap& map, const Discretisation& d, std::span<const PairState> pairs,
                                   std::span<const double> b0, double residual, const ApertureSettings& a) {
  const std::size_t m = d.elements();
  ElementApertures out;
  out.mechanical.resize(m);
  out.hydraulic.resize(m);
  out.closure.assign(m, 0.0);
  out.dilation.assign(m, 0.0);
  std::vector<FractureId> low;
  for (std::size_t e = 0; e < m; ++e) {
    double covered = 0.0, c = 0.0, dil = 0.0;
    for (int k = map.begin[e]; k < map.begin[e + 1]; ++k) {
      const double w = map.weight[std::size_t(k)];
      const PairState& p = pairs[std::size_t(map.pair[std::size_t(k)])];
      covered += w, c += w * p.closure, dil += w * p.dilation;
    }
    // The part of the element on no pair counts with zero closure and dilation.
    const double extent = std::max(covered, map.extent[e]);
    if (extent > 0) c /= extent, dil /= extent;
    out.closure[e] = c;
    out.dilation[e] = dil;
    const double b = b0[std::size_t(d.element_fracture[e])] - c + dil;
    if (b < residual) {
      ++out.at_residual;
      out.residual_excess = std::max(out.residual_excess, residual - b);
      low.push_back(d.fracture_source.empty() ? d.element_fracture[e] : d.fracture_source[d.element_fracture[e]]);
    }
    out.mechanical[e] = std::max(b, residual);
    out.hydraulic[e] = hydraulic_aperture(out.mechanical[e], a);
  }
  std::sort(low.begin(), low.end());
  low.erase(std::unique(low.begin(), low.end()), low.end());
  out.residual_fractures = std::move(low);
  return out;
}

std::vector<double> element_pressure(const Discretisation& d, std::span<const double> head, double rho_g) {
  const int k = d.nodes_per_element;
  std::vector<double> p(d.elements(), 0.0);
  for (std::size_t e = 0; e < p.size(); ++e) {
    for (int j = 0; j < k; ++j) {
      const std::size_t n = std::size_t(d.element_nodes[e * k + j]);
      p[e] += rho_g * (head[n] - d.node_xyz[3 * n + 2]);
    }
    p[e] /= k;
  }
  return p;
}

std::vector<double> pair_pressure(const FaceMap& map, const Discretisation& d, const Network& net,
                                  std::span<const double> element_pressure, double fallback) {
  std::vector<double> num(map.pairs.size(), 0.0), den(map.pairs.size(), 0.0);
  for (std::size_t e = 0; e < d.elements(); ++e)
    for (int k = map.begin[e]; k < map.begin[e + 1]; ++k) {
      const std::size_t p = std::size_t(map.pair[std::size_t(k)]);
      num[p] += map.weight[std::size_t(k)] * element_pressure[e];
      den[p] += map.weight[std::size_t(k)];
    }
  // Mean over each source fracture's elements, for the pairs no element covers.
  std::vector<double> fnum, fden;
  for (std::size_t e = 0; e < d.elements(); ++e) {
    const FractureId f = net.fractures[std::size_t(d.element_fracture[e])].source;
    if (f < 0) continue;
    if (std::size_t(f) >= fnum.size()) fnum.resize(std::size_t(f) + 1, 0.0), fden.resize(std::size_t(f) + 1, 0.0);
    fnum[std::size_t(f)] += map.extent[e] * element_pressure[e];
    fden[std::size_t(f)] += map.extent[e];
  }
  std::vector<double> out(map.pairs.size(), fallback);
  for (std::size_t p = 0; p < out.size(); ++p) {
    const std::size_t f = std::size_t(map.pairs[p].fracture);
    if (den[p] > 0) out[p] = num[p] / den[p];
    else if (f < fden.size() && fden[f] > 0) out[p] = fnum[f] / fden[f];
  }
  return out;
}

}  // namespace talus::flow
