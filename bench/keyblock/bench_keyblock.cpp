// Key-block benchmarks: pyramid enumeration (2^n codes with emptiness, finiteness, mode) and the
// maximum-block construction (slope wedge, tunnel perimeter and end wedges). Figures: docs/performance/keyblock.md.
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/orientation.hpp"
#include "keyblock/block_theory.hpp"
#include "keyblock/maximum_blocks.hpp"

using namespace talus;
using namespace talus::keyblock;

namespace {

std::vector<JointPlane> planes(int n) {
  // Deterministic, well-spread orientations (golden-angle dip directions, dips 30..85).
  std::vector<JointPlane> p;
  for (int i = 0; i < n; ++i) {
    JointPlane j;
    j.normal = normal_from_dip(30.0 + std::fmod(37.0 * i, 55.0), std::fmod(137.508 * i, 360.0));
    j.friction_angle = 30.0;
    p.push_back(j);
  }
  return p;
}

void BM_PyramidEnumeration(benchmark::State& state) {
  const std::vector<JointPlane> p = planes(int(state.range(0)));
  const FreeSurface face{
      "face", {normal_from_dip(70, 180), normal_from_dip(10, 180)}, false, Vec3::Zero(), Vec3::Zero()};
  for (auto _ : state) benchmark::DoNotOptimize(analyze_pyramids(p, face, Vec3(0, 0, -1)));
  state.SetItemsProcessed(state.iterations() * (int64_t(1) << state.range(0)));
}
BENCHMARK(BM_PyramidEnumeration)->DenseRange(2, 8, 1)->Arg(10);

void BM_SlopeWedge(benchmark::State& state) {
  JointPlane a, b;
  a.normal = normal_from_dip(45, 105);
  b.normal = normal_from_dip(70, 235);
  const JointPlane two[2] = {a, b};
  SlopeGeometry g;
  g.face_dip = 65;
  g.face_dip_direction = 185;
  g.upper_dip = 12;
  g.upper_dip_direction = 195;
  g.height = 40;
  for (auto _ : state) benchmark::DoNotOptimize(analyze_slope(two, g, Loads{}));
}
BENCHMARK(BM_SlopeWedge);

void BM_TunnelWedges(benchmark::State& state) {
  JointPlane s[3];
  s[0].normal = normal_from_dip(70, 20);
  s[1].normal = normal_from_dip(45, 145);
  s[2].normal = normal_from_dip(80, 260);
  TunnelGeometry t;
  t.trend = 30;
  const int n = int(state.range(0));
  for (int k = 0; k < n; ++k) t.section.emplace_back(3.5 * std::cos(2 * kPi * k / n), 3.5 * std::sin(2 * kPi * k / n));
  for (auto _ : state) benchmark::DoNotOptimize(analyze_tunnel(s, t, Loads{}));
}
BENCHMARK(BM_TunnelWedges)->Arg(4)->Arg(16)->Arg(48);

}  // namespace

BENCHMARK_MAIN();
