// Fracture generation: joint-set planes (spacing distributions, Fisher scatter, persistence patches),
// explicit fractures, DFN discs; tunnel planes; the open-fracture fraction of a face.
#include <algorithm>
#include <cmath>

#include "blocks/cutter.hpp"
#include "blocks/polygon.hpp"
#include "core/error.hpp"
#include "core/orientation.hpp"
#include "core/rng.hpp"

namespace talus::blocks {

namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
double unit_from(std::uint64_t h) { return double(h >> 11) * 0x1.0p-53; }

/// Normal drawn from the Fisher distribution of concentration kappa about `mean` (kappa > 0):
/// cos(theta) = 1 + ln(u + (1 - u) exp(-2 kappa)) / kappa, azimuth uniform (Fisher 1953).
Vec3 fisher_sample(const Vec3& mean, double kappa, Rng& rng) {
  const double u = rng.uniform();
  const double c = std::clamp(1.0 + std::log(u + (1.0 - u) * std::exp(-2.0 * kappa)) / kappa, -1.0, 1.0);
  const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
  const double phi = 2.0 * kPi * rng.uniform();
  const Vec3 e1 = mean.unitOrthogonal(), e2 = mean.cross(e1);
  return (c * mean + s * (std::cos(phi) * e1 + std::sin(phi) * e2)).normalized();
}

Vec3 upward(Vec3 n) { return (n.z() < 0 || (n.z() == 0 && (n.y() < 0 || (n.y() == 0 && n.x() < 0)))) ? Vec3(-n) : n; }

struct Bounds {
  Vec3 lo, hi;
};

Bounds domain_bounds(const DomainSettings& d) {
  if (d.type == "prism") {
    Bounds b{Vec3::Constant(1e300), Vec3::Constant(-1e300)};
    for (const Vec3& p : d.section) {
      b.lo = b.lo.cwiseMin(p).cwiseMin(p + d.extrusion);
      b.hi = b.hi.cwiseMax(p).cwiseMax(p + d.extrusion);
    }
    return b;
  }
  return {d.min, d.max};
}

double gap(const JointSetSettings& js, Rng& rng) {
  switch (js.spacing_distribution) {
    case SpacingDistribution::Constant: return js.spacing;
    case SpacingDistribution::Exponential: return rng.exponential(js.spacing);
    case SpacingDistribution::Lognormal: {
      const double sd = js.spacing_sd > 0 ? js.spacing_sd : 0.5 * js.spacing;
      const double s2 = std::log(1.0 + sd * sd / (js.spacing * js.spacing));
      const double mu = std::log(js.spacing) - 0.5 * s2;
      return std::exp(rng.normal(mu, std::sqrt(s2)));
    }
  }
  return js.spacing;
}

void check(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw InputError("", 0, key, what);
}

}  // namespace

double model_tolerance(const ModelSettings& s) {
  const Bounds b = domain_bounds(s.domain);
  return s.cut.tolerance * (b.hi - b.lo).norm();
}

std::vector<Fracture> generate_fractures(const ModelSettings& s, std::uint64_t seed) {
  std::vector<Fracture> out;
  const Bounds b = domain_bounds(s.domain);
  const Vec3 corner_lo = b.lo, corner_hi = b.hi;
  for (std::size_t k = 0; k < s.joint_sets.size(); ++k) {
    const JointSetSettings& js = s.joint_sets[k];
    const std::string key = "joint_set[" + std::to_string(k) + "]";
    check(js.spacing > 0 && std::isfinite(js.spacing), key + ".spacing", "spacing must be a finite number > 0");
    check(js.persistence > 0 && js.persistence <= 1, key + ".persistence", "persistence must be in (0, 1]");
    check(js.fisher_k >= 0, key + ".fisher_k", "fisher_k must be >= 0");
    const Vec3 m = normal_from_dip(js.dip, js.dip_direction);
    // Range of the domain along the mean normal, extended so that scattered planes still cover it.
    double pmin = 1e300, pmax = -1e300;
    for (int c = 0; c < 8; ++c) {
      const Vec3 p(c & 1 ? corner_hi.x() : corner_lo.x(), c & 2 ? corner_hi.y() : corner_lo.y(),
                   c & 4 ? corner_hi.z() : corner_lo.z());
      pmin = std::min(pmin, m.dot(p));
      pmax = std::max(pmax, m.dot(p));
    }
    const double expected = (pmax - pmin) / js.spacing;
    check(expected < 2e6, key + ".spacing", "spacing is so small that the set would have more than 2e6 planes");
    Rng spacing_rng = Rng::derived(seed, 2 * k);
    Rng orientation_rng = Rng::derived(seed, 2 * k + 1);
    const double d0 = m.dot(js.origin);
    std::vector<double> offsets;
    if (js.spacing_distribution == SpacingDistribution::Constant) {
      // Integer multiples of the spacing from the origin plane, so the planes are exact and reproducible.
      const double k_lo = std::ceil((pmin - d0) / js.spacing), k_hi = std::floor((pmax - d0) / js.spacing);
      for (double i = k_lo; i <= k_hi; i += 1.0) offsets.push_back(d0 + i * js.spacing);
    } else {
      std::vector<double> down;
      for (double d = d0 - gap(js, spacing_rng); d >= pmin; d -= gap(js, spacing_rng)) down.push_back(d);
      offsets.assign(down.rbegin(), down.rend());
      for (double d = d0; d <= pmax; d += gap(js, spacing_rng)) offsets.push_back(d);
    }
    const double h = js.patch_size > 0 ? js.patch_size : js.spacing;
    for (double d : offsets) {
      Fracture f;
      f.joint_set = int(k);
      f.aperture = js.aperture;
      const Vec3 on_mean = js.origin + (d - d0) * m;  // point of the nominal plane
      Vec3 n = m;
      if (js.fisher_k > 0) {
        n = fisher_sample(m, js.fisher_k, orientation_rng);
        if (n.dot(m) < 0) n = -n;
      }
      f.plane = {n, n.dot(on_mean)};
      f.center = on_mean;
      if (js.persistence < 1.0) {
        f.shape = FractureShape::Patches;
        f.persistence = js.persistence;
        f.patch_size = h;
        f.patch_seed = mix(seed ^ mix(0x5EEDull + k) ^ mix(out.size()));
      }
      f.id = FractureId(out.size());
      out.push_back(std::move(f));
    }
  }
  for (std::size_t k = 0; k < s.fractures.size(); ++k) {
    const FractureSettings& fs = s.fractures[k];
    const std::string key = "fracture[" + std::to_string(k) + "]";
    Fracture f;
    f.aperture = fs.aperture;
    if (!fs.polygon.empty()) {
      check(fs.polygon.size() >= 3, key + ".polygon", "a polygon needs at least 3 vertices");
      Vec3 n = polygon_normal(fs.polygon);
      check(n.norm() > 0, key + ".polygon", "the polygon has no area");
      n.normalize();
      const Vec3 c = polygon_centroid(fs.polygon);
      const double extent = (fs.polygon[0] - c).norm();
      for (std::size_t i = 0; i < fs.polygon.size(); ++i) {
        check(std::abs(n.dot(fs.polygon[i] - c)) <= 1e-6 * extent, key + ".polygon",
              "the polygon is not planar (vertex " + std::to_string(i) + ")");
        const Vec3& a = fs.polygon[i];
        const Vec3& bb = fs.polygon[(i + 1) % fs.polygon.size()];
        const Vec3& cc = fs.polygon[(i + 2) % fs.polygon.size()];
        check((bb - a).cross(cc - bb).dot(n) > 0, key + ".polygon",
              "the polygon is not strictly convex (at vertex " + std::to_string((i + 1) % fs.polygon.size()) + ")");
      }
      const Vec3 up = upward(n);
      f.polygon = fs.polygon;
      if (up.dot(n) < 0) std::reverse(f.polygon.begin(), f.polygon.end());
      f.plane = {up, up.dot(c)};
      f.center = c;
      f.shape = FractureShape::Polygon;
      double r = 0.0;
      for (const Vec3& p : fs.polygon) r = std::max(r, (p - c).norm());
      f.radius = r;
    } else {
      check(fs.radius > 0, key + ".radius", "radius must be > 0");
      const Vec3 n = normal_from_dip(fs.dip, fs.dip_direction);
      f.plane = {n, n.dot(fs.center)};
      f.center = fs.center;
      f.radius = fs.radius;
      f.shape = std::isinf(fs.radius) ? FractureShape::Persistent : FractureShape::Disc;
    }
    f.id = FractureId(out.size());
    out.push_back(std::move(f));
  }
  for (std::size_t k = 0; k < s.dfn.size(); ++k) {
    const DfnSettings& ds = s.dfn[k];
    const std::string key = s.dfn.size() == 1 ? std::string("dfn") : "dfn[" + std::to_string(k) + "]";
    if (!(ds.p32 > 0)) continue;
    Vec3 lo = ds.region_min, hi = ds.region_max;
    if (!(lo.array() <= hi.array()).all()) {
      lo = b.lo;
      hi = b.hi;
    }
    check(((hi - lo).array() > 0).all(), key + ".region_min", "the DFN region has no volume");
    // E[r^2] of the radius distribution, so that E[count] * pi E[r^2] = P32 * V.
    double mean_r2 = 0.0;
    if (ds.radius_distribution == RadiusDistribution::PowerLaw) {
      check(ds.radius_min > 0 && ds.radius_max > ds.radius_min, key + ".radius_max",
            "power law needs 0 < radius_min < radius_max");
      check(ds.exponent > 1, key + ".exponent", "power-law exponent must be > 1");
      const double a = ds.exponent, r0 = ds.radius_min, r1 = ds.radius_max;
      const double c = (1.0 - a) / (std::pow(r1, 1.0 - a) - std::pow(r0, 1.0 - a));
      mean_r2 = std::abs(a - 3.0) < 1e-12 ? c * std::log(r1 / r0)
                                          : c * (std::pow(r1, 3.0 - a) - std::pow(r0, 3.0 - a)) / (3.0 - a);
    } else {
      check(ds.radius_mean > 0 && ds.radius_sd > 0, key + ".radius_sd",
            "lognormal radii need radius_mean > 0 and radius_sd > 0");
      mean_r2 = ds.radius_mean * ds.radius_mean + ds.radius_sd * ds.radius_sd;
    }
    const double volume = (hi - lo).prod();
    const double mean_count = ds.p32 * volume / (kPi * mean_r2);
    check(mean_count < 1e6, key + ".p32", "P32 gives more than 1e6 discs in the region");
    Rng rng = Rng::derived(seed, 1000 + k);
    const std::uint64_t count = rng.poisson(mean_count);
    const Vec3 mean_n = normal_from_dip(ds.dip, ds.dip_direction);
    const double s2 = std::log(1.0 + ds.radius_sd * ds.radius_sd / (ds.radius_mean * ds.radius_mean));
    const double mu = std::log(std::max(ds.radius_mean, 1e-300)) - 0.5 * s2;
    for (std::uint64_t i = 0; i < count; ++i) {
      Fracture f;
      f.dfn = int(k);
      f.aperture = ds.aperture;
      f.shape = FractureShape::Disc;
      f.center = Vec3(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()), rng.uniform(lo.z(), hi.z()));
      if (ds.radius_distribution == RadiusDistribution::PowerLaw) {
        const double a = ds.exponent, r0 = ds.radius_min, r1 = ds.radius_max, u = rng.uniform();
        f.radius =
            std::pow(std::pow(r0, 1.0 - a) + u * (std::pow(r1, 1.0 - a) - std::pow(r0, 1.0 - a)), 1.0 / (1.0 - a));
      } else {
        f.radius = std::exp(rng.normal(mu, std::sqrt(s2)));
      }
      const Vec3 n = upward(ds.fisher_k > 0 ? fisher_sample(mean_n, ds.fisher_k, rng) : rng.unit_vector());
      f.plane = {n, n.dot(f.center)};
      f.id = FractureId(out.size());
      out.push_back(std::move(f));
    }
  }
  return out;
}

std::vector<std::vector<Vec3>> patch_squares(const Fracture& f, const std::vector<Vec3>& region) {
  std::vector<std::vector<Vec3>> out;
  if (f.shape != FractureShape::Patches || region.empty()) return out;
  const Vec3 n = f.plane.normal, u = n.unitOrthogonal(), v = n.cross(u);
  const double h = f.patch_size, side = std::sqrt(f.persistence) * h;
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (const Vec3& p : region) {
    umin = std::min(umin, u.dot(p - f.center));
    umax = std::max(umax, u.dot(p - f.center));
    vmin = std::min(vmin, v.dot(p - f.center));
    vmax = std::max(vmax, v.dot(p - f.center));
  }
  const double uc = u.dot(f.center), vc = v.dot(f.center);
  for (double i = std::floor(umin / h); i * h < umax; i += 1.0)
    for (double j = std::floor(vmin / h); j * h < vmax; j += 1.0) {
      const std::uint64_t hash = mix(f.patch_seed ^ mix(std::uint64_t(std::int64_t(i)) * 0x9E37ull) ^
                                     mix(std::uint64_t(std::int64_t(j)) * 0x85EBull + 1));
      const double x0 = i * h + (h - side) * unit_from(hash), y0 = j * h + (h - side) * unit_from(mix(hash));
      std::vector<Vec3> q = region;
      q = clip_polygon(q, Plane{-u, -(uc + x0)});
      q = clip_polygon(q, Plane{u, uc + x0 + side});
      q = clip_polygon(q, Plane{-v, -(vc + y0)});
      q = clip_polygon(q, Plane{v, vc + y0 + side});
      if (q.size() >= 3) out.push_back(std::move(q));
    }
  return out;
}

double fracture_fraction(const Fracture& f, const std::vector<Vec3>& face) {
  const double area = polygon_area(face);
  if (!(area > 0)) return 0.0;
  double open = area;
  switch (f.shape) {
    case FractureShape::Persistent: return 1.0;
    case FractureShape::Disc: open = polygon_disc_overlap(face, f.center, f.radius); break;
    case FractureShape::Polygon: open = polygon_polygon_overlap(face, f.polygon, f.plane.normal); break;
    case FractureShape::Patches: {
      open = 0.0;
      for (const std::vector<Vec3>& q : patch_squares(f, face)) open += polygon_area(q);
      break;
    }
  }
  return std::clamp(open / area, 0.0, 1.0);
}

std::vector<Plane> tunnel_planes(const TunnelSettings& t) {
  check(t.sides >= 3, "domain.tunnel.sides", "a tunnel section needs at least 3 sides");
  const Vec3 a = line_from_trend_plunge(t.trend, t.plunge);
  Vec3 e1 = a.cross(Vec3::UnitZ());
  e1 = e1.norm() > 1e-12 ? Vec3(e1.normalized()) : Vec3::UnitX();
  const Vec3 e2 = e1.cross(a);
  std::vector<std::pair<double, double>> sec;  // counter-clockwise in (e1, e2)
  switch (t.shape) {
    case TunnelShape::Circle:
      check(t.radius > 0, "domain.tunnel.radius", "radius must be > 0");
      for (int k = 0; k < t.sides; ++k) {
        const double th = 2.0 * kPi * k / t.sides;
        sec.emplace_back(t.radius * std::cos(th), t.radius * std::sin(th));
      }
      break;
    case TunnelShape::Rectangle:
      check(t.width > 0 && t.height > 0, "domain.tunnel.width", "width and height must be > 0");
      sec = {{-t.width / 2, -t.height / 2},
             {t.width / 2, -t.height / 2},
             {t.width / 2, t.height / 2},
             {-t.width / 2, t.height / 2}};
      break;
    case TunnelShape::Horseshoe:
      // Flat floor `height` below the arch centre, vertical walls, semicircular arch of `sides` segments.
      check(t.radius > 0 && t.height > 0, "domain.tunnel.radius", "radius and height must be > 0");
      sec.emplace_back(-t.radius, -t.height);
      sec.emplace_back(t.radius, -t.height);
      for (int k = 0; k <= t.sides; ++k) {
        const double th = kPi * k / t.sides;
        sec.emplace_back(t.radius * std::cos(th), t.radius * std::sin(th));
      }
      break;
  }
  std::vector<Plane> planes;
  for (std::size_t k = 0; k < sec.size(); ++k) {
    const auto [s0, t0] = sec[k];
    const auto [s1, t1] = sec[(k + 1) % sec.size()];
    Vec3 n = (t1 - t0) * e1 - (s1 - s0) * e2;
    n.normalize();
    planes.push_back({n, n.dot(t.center + s0 * e1 + t0 * e2)});
  }
  return planes;
}

}  // namespace talus::blocks
