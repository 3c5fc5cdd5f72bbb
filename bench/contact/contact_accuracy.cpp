// Accuracy against cost, per narrow-phase method: random polyhedron pairs (random orientations, gap from
// -10 % to +1 % of the block size) and face-face pairs, each compared with the exact reference.
// Usage: contact_accuracy <out.csv> [pairs]. Writes one row per method and pair family.
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "support/contact_shapes.hpp"
#include "contact/exact_reference.hpp"
#include "contact/narrow_phase.hpp"

using namespace talus;
using namespace talus::contact;

namespace {

struct Sample {
  ConvexPolyhedron a, b;
  double size;
  ExactResult ref;
};

double sat_gap(const ConvexPolyhedron& a, const ConvexPolyhedron& b) {
  NarrowPhaseSettings s;
  s.interaction_range = 1e300;
  Manifold m;
  polyhedron_polyhedron_common_plane(a, b, s, m);
  return m.gap;
}

std::vector<Sample> random_pairs(int n) {
  Rng rng(3);
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) {
    const auto shape = [&]() {
      if (rng.uniform() < 0.5)
        return test::box_shape(Vec3(rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7)));
      return test::random_polyhedron(rng, 10,
                                     Vec3(rng.uniform(0.4, 0.7), rng.uniform(0.4, 0.7), rng.uniform(0.4, 0.7)));
    };
    const ConvexPolyhedron la = shape(), lb = shape();
    Sample s;
    s.a = test::at(la, Vec3::Zero(), test::random_rotation(rng));
    const Quat qb = test::random_rotation(rng);
    const Vec3 u = rng.unit_vector();
    s.size = std::min(la.min_width, lb.min_width);
    const double target = s.size * rng.uniform(-0.10, 0.01);
    double lo = 0, hi = la.radius + lb.radius + 1.0;
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (sat_gap(s.a, test::at(lb, mid * u, qb)) < target ? lo : hi) = mid;
    }
    s.b = test::at(lb, 0.5 * (lo + hi) * u, qb);
    s.ref = exact_reference(s.a, s.b);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Sample> face_pairs(int n) {
  Rng rng(4);
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) {
    const Vec3 ha(rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7));
    const Vec3 hb(rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7));
    const Quat qa = test::random_rotation(rng);
    const Quat qb = qa * Quat(Eigen::AngleAxisd(rng.uniform(0, 2 * kPi), Vec3::UnitZ()));
    const Vec3 up = qa * Vec3::UnitZ();
    Sample s;
    s.size = 2 * std::min(ha.minCoeff(), hb.minCoeff());
    const double g = s.size * rng.uniform(-0.10, 0.01);
    const Vec3 lateral = qa * Vec3(rng.uniform(-0.5, 0.5) * ha.x(), rng.uniform(-0.5, 0.5) * ha.y(), 0);
    s.a = test::at(test::box_shape(ha), Vec3::Zero(), qa);
    s.b = test::at(test::box_shape(hb), up * (ha.z() + hb.z() + g) + lateral, qb);
    s.ref = exact_reference(s.a, s.b);
    out.push_back(std::move(s));
  }
  return out;
}

void run(const char* family, const std::vector<Sample>& samples, Method method, FILE* csv) {
  NarrowPhaseSettings st;
  st.method = method;
  NarrowPhase np(st);
  std::vector<Manifold> ms(samples.size());
  std::vector<char> hit(samples.size());
  // Timing: process CPU time (the machine is shared), repeating the whole set for at least 0.3 s.
  int reps = 0;
  const std::clock_t t0 = std::clock();
  double elapsed = 0;
  do {
    for (std::size_t i = 0; i < samples.size(); ++i) {
      np = NarrowPhase([&] {
        NarrowPhaseSettings x = st;
        x.interaction_range = 0.02 * samples[i].size;
        return x;
      }());
      hit[i] = np.detect(0, samples[i].a, 1, samples[i].b, ms[i]);
    }
    ++reps;
    elapsed = double(std::clock() - t0) / CLOCKS_PER_SEC;
  } while (elapsed < 0.3);
  const double ns = 1e9 * elapsed / (double(reps) * double(samples.size()));
  std::vector<double> gap_err, angle, sep_err;  // overlapping pairs; separated pairs
  int fallbacks = 0, misses = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!hit[i]) {
      ++misses;
      continue;
    }
    fallbacks += ms[i].fallback;
    const double e = std::abs(ms[i].gap - samples[i].ref.gap) / samples[i].size;
    (samples[i].ref.gap < 0 ? gap_err : sep_err).push_back(e);
    if (samples[i].ref.gap < 0)
      angle.push_back(std::acos(std::clamp(ms[i].normal.dot(samples[i].ref.normal), -1.0, 1.0)));
  }
  std::sort(gap_err.begin(), gap_err.end());
  std::sort(angle.begin(), angle.end());
  std::sort(sep_err.begin(), sep_err.end());
  const auto pct = [](const std::vector<double>& v, double q) {
    return v.empty() ? 0.0 : v[std::size_t(q * double(v.size() - 1))];
  };
  std::fprintf(csv, "%s,%s,%zu,%.1f,%.3e,%.3e,%.3e,%.3e,%.3e,%d,%d\n", family, to_string(method), samples.size(), ns,
               pct(gap_err, 0.5), pct(gap_err, 1.0), pct(angle, 0.5), pct(angle, 1.0), pct(sep_err, 1.0), fallbacks,
               misses);
  std::printf(
      "%-9s %-12s ns/pair %9.1f overlap gap err/L median %.2e max %.2e angle median %.2e max %.2e; "
      "separated gap err/L max %.2e; fallbacks %d misses %d\n",
      family, to_string(method), ns, pct(gap_err, 0.5), pct(gap_err, 1.0), pct(angle, 0.5), pct(angle, 1.0),
      pct(sep_err, 1.0), fallbacks, misses);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <out.csv> [pairs]\n", argv[0]);
    return 2;
  }
  const int n = argc > 2 ? std::atoi(argv[2]) : 2000;
  FILE* csv = std::fopen(argv[1], "w");
  if (!csv) {
    std::fprintf(stderr, "cannot write %s\n", argv[1]);
    return 2;
  }
  std::fprintf(csv,
               "family,method,pairs,ns_per_pair,gap_err_median,gap_err_max,angle_median_rad,angle_max_rad,separated_"
               "gap_err_max,fallbacks,misses\n");
  const std::vector<Sample> rp = random_pairs(n), fp = face_pairs(n);
  for (Method m : {Method::CommonPlane, Method::Gjk, Method::Exact}) {
    run("random", rp, m, csv);
    run("face_face", fp, m, csv);
  }
  std::fclose(csv);
  return 0;
}
