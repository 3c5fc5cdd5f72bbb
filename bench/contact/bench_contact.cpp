// Contact detection speed: ns per pair per method and contact type; a full detection pass (pose, bounds,
// broad phase rebuild, narrow phase) over dense 10^3..10^5-block assemblies.
#include <benchmark/benchmark.h>

#include "support/dense_grid.hpp"
#include "contact/broad_phase.hpp"
#include "contact/narrow_phase.hpp"
#include "core/simd/dispatch.hpp"

namespace talus::contact {
namespace {

ConvexPolyhedron cube_at(const Vec3& p, const Quat& q = Quat::Identity()) {
  static const ConvexPolyhedron cube =
      ConvexPolyhedron::from_block(blocks::Polyhedron::box(Vec3::Constant(-0.5), Vec3::Constant(0.5)), Vec3::Zero());
  Pose pose;
  pose.position = p;
  pose.orientation = q;
  return cube.posed(pose);
}

/// Pair of posed cubes producing the given contact type with the common-plane method.
std::pair<ConvexPolyhedron, ConvexPolyhedron> pair_of(ContactType t) {
  const ConvexPolyhedron a = cube_at(Vec3::Zero());
  switch (t) {
    case ContactType::FaceFace:
      return {a, cube_at(Vec3(0.3, 0.1, 1.0 - 1e-4), Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ())))};
    case ContactType::EdgeFace:
      return {a, cube_at(Vec3(0.1, 0, 0.5 + std::sqrt(0.5) - 1e-4), Quat(Eigen::AngleAxisd(kPi / 4, Vec3::UnitX())))};
    case ContactType::VertexFace:
      return {a,
              cube_at(Vec3(0.1, 0.2, 0.5 + std::sqrt(3.0) / 2 - 1e-4),
                      Quat::FromTwoVectors(Vec3(1, 1, 1).normalized(), -Vec3::UnitZ()))};
    case ContactType::EdgeEdge: {
      // a's top edge along y (a turned 45 deg about y) against b's bottom edge along x.
      const ConvexPolyhedron ar = cube_at(Vec3::Zero(), Quat(Eigen::AngleAxisd(kPi / 4, Vec3::UnitY())));
      return {ar, cube_at(Vec3(0, 0, 2 * std::sqrt(0.5) - 1e-4), Quat(Eigen::AngleAxisd(kPi / 4, Vec3::UnitX())))};
    }
    default:  // separated by 0.1 m: no contact
      return {a, cube_at(Vec3(0.2, 0.3, 1.6), Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized())))};
  }
}

void BM_NarrowPair(benchmark::State& state) {
  const auto method = Method(state.range(0));
  const auto type = ContactType(state.range(1));
  const auto [a, b] = pair_of(type);
  NarrowPhaseSettings s;
  s.method = method;
  NarrowPhase np(s);
  Manifold m;
  bool hit = false;
  for (auto _ : state) {
    hit = np.detect(0, a, 1, b, m);
    benchmark::DoNotOptimize(hit);
  }
  state.SetLabel(std::string(to_string(method)) + "/" + (hit ? to_string(m.type) : "no_contact") +
                 (np.counters().fallbacks ? "/fallback" : ""));
  state.SetItemsProcessed(state.iterations());
}
void NarrowArgs(benchmark::internal::Benchmark* b) {
  for (int m : {0, 1, 2})
    for (ContactType t : {ContactType::FaceFace, ContactType::EdgeFace, ContactType::VertexFace, ContactType::EdgeEdge,
                          ContactType::None})
      b->Args({m, int(t)});
}
BENCHMARK(BM_NarrowPair)->Apply(NarrowArgs);

/// Full detection pass: pose every block, bounds, broad-phase rebuild, narrow phase over all pairs.
void BM_DetectionPass(benchmark::State& state) {
  const int side = int(state.range(0));
  const auto kind = BroadPhaseKind(state.range(1));
  const scenes::Assembly as = scenes::dense_grid(side);
  const std::size_t n = as.local.size();
  std::vector<Shape> world(n, Shape(ConvexPolyhedron{}));
  std::vector<blocks::Aabb> bounds(n);
  BroadPhaseSettings bs;
  bs.kind = kind;
  bs.skin = 0.01;
  auto broad = make_broad_phase(bs);
  NarrowPhaseSettings ns;
  ns.simd_lanes = state.range(2) != 0 ? simd::kWidest : simd::kScalar;
  NarrowPhase narrow(ns);
  Manifold m;
  std::size_t contacts = 0, pairs = 0;
  const auto pass = [&]() {
    for (std::size_t i = 0; i < n; ++i) {
      auto& p = std::get<ConvexPolyhedron>(world[i]);
      as.local[i].pose_into(as.poses[i], p);
      bounds[i] = p.bounds();
    }
    broad->invalidate();
    broad->update(bounds);
    contacts = 0;
    for (const BodyPair& pr : broad->pairs()) contacts += narrow.detect(pr.a, world[pr.a], pr.b, world[pr.b], m);
    pairs = broad->pairs().size();
  };
  // One untimed pass first: it allocates the posed shapes and the broad phase's buffers, which a
  // simulation does once, not every step. Without it a 1-iteration run (10^5 blocks) times the
  // allocation and first-touch page faults of ~50 MB as well.
  pass();
  for (auto _ : state) pass();
  state.counters["blocks"] = double(n);
  state.counters["pairs"] = double(pairs);
  state.counters["contacts"] = double(contacts);
  state.counters["ns_per_block"] =
      benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(to_string(kind)) + (ns.simd_lanes != simd::kScalar ? "" : " scalar"));
}
// Args: blocks per side, broad phase (0 cell grid, 1 aabb tree), AVX2 Gauss-map test (1 on, 0 off).
BENCHMARK(BM_DetectionPass)
    ->Args({10, 0, 1})
    ->Args({22, 0, 1})
    ->Args({47, 0, 1})
    ->Args({22, 1, 1})
    ->Args({47, 1, 1})
    ->Args({22, 0, 0})
    ->Args({47, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// Broad phase alone (rebuild) on the same assemblies.
void BM_BroadPhaseRebuild(benchmark::State& state) {
  const int side = int(state.range(0));
  const scenes::Assembly as = scenes::dense_grid(side);
  std::vector<blocks::Aabb> bounds;
  for (std::size_t i = 0; i < as.local.size(); ++i) bounds.push_back(as.local[i].posed(as.poses[i]).bounds());
  BroadPhaseSettings bs;
  bs.kind = BroadPhaseKind(state.range(1));
  bs.skin = 0.01;
  auto broad = make_broad_phase(bs);
  for (auto _ : state) {
    broad->invalidate();
    broad->update(bounds);
    benchmark::DoNotOptimize(broad->pairs().data());
  }
  state.counters["pairs"] = double(broad->pairs().size());
  state.SetLabel(to_string(bs.kind));
}
BENCHMARK(BM_BroadPhaseRebuild)
    ->Args({22, 0})
    ->Args({47, 0})
    ->Args({22, 1})
    ->Args({47, 1})
    ->Args({10, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace talus::contact

BENCHMARK_MAIN();
