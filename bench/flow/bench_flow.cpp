// Flow benchmarks: the 10,000-disc DFN (network + graph solve; target <= 2 s on one core) and the
// conforming mesh (meshed + solved; target 1 M unknowns in <= 20 s on one core). Figures and the commands
// that reproduce them: docs/performance/flow.md.
#include <benchmark/benchmark.h>

#include "core/timer.hpp"
#include "scenes.hpp"

using namespace talus;
using namespace talus::flow;

namespace {

const std::vector<blocks::Fracture>& dfn10k() {
  static const std::vector<blocks::Fracture> fr = bench::dfn(1.0);
  return fr;
}

// Network + graph + face solve of the 10,119-disc DFN, with the shipped defaults (Delaunay pipes, auto = CG).
void BM_Dfn10kNetworkAndGraph(benchmark::State& state) {
  const FlowSettings s = bench::x_gradient("graph");
  FlowRun r;
  for (auto _ : state) {
    r = run_flow(dfn10k(), Vec3::Zero(), Vec3::Constant(100.0), s, 1);
    benchmark::DoNotOptimize(r.faces->inflow);
  }
  state.counters["discs"] = double(dfn10k().size());
  state.counters["unknowns"] = double(r.unknowns);
  state.counters["network_s"] = r.network_s;
  state.counters["graph_s"] = r.discretise_s;
  state.counters["solve_s"] = r.solve_s;
  state.counters["cg_iterations"] = r.faces->report.iterations;
}
BENCHMARK(BM_Dfn10kNetworkAndGraph)->Unit(benchmark::kMillisecond)->Iterations(3);

// Network only (pairs, traces, clusters): the part of the above that does not depend on the method.
void BM_Dfn10kNetwork(benchmark::State& state) {
  const FlowSettings s = bench::x_gradient("graph");
  for (auto _ : state)
    benchmark::DoNotOptimize(build_network(dfn10k(), Vec3::Zero(), Vec3::Constant(100.0), s.network, 0x3));
}
BENCHMARK(BM_Dfn10kNetwork)->Unit(benchmark::kMillisecond)->Iterations(3);

// Conforming mesh of the 2,404-disc DFN at element size h [cm] (state.range), meshed and solved (auto = CHOLMOD).
void BM_MeshDfn(benchmark::State& state) {
  static const std::vector<blocks::Fracture> fr = bench::dfn(0.3);
  const FlowSettings s = bench::x_gradient("mesh", double(state.range(0)) / 100.0);
  FlowRun r;
  for (auto _ : state) {
    r = run_flow(fr, Vec3::Zero(), Vec3::Constant(100.0), s, 1);
    benchmark::DoNotOptimize(r.faces->inflow);
  }
  state.counters["unknowns"] = double(r.unknowns);
  state.counters["mesh_s"] = r.discretise_s;
  state.counters["solve_s"] = r.solve_s;
}
BENCHMARK(BM_MeshDfn)->Arg(300)->Arg(150)->Arg(80)->Arg(50)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
