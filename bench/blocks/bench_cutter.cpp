// Cutter scaling: a 100 m cube cut by three joint sets into ~1e3, 1e4, 1e5 blocks (orthogonal sets and
// oblique sets), and a DFN case. Besides the Google Benchmark report, `--csv=FILE` writes
// "case,blocks,wall_seconds,cpu_seconds" rows (mean per cut) for plot_cutter.gp.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "blocks/cutter.hpp"

namespace {

using namespace talus;
using namespace talus::blocks;

struct Row {
  std::string name;
  std::size_t blocks;
  double seconds;      // wall time per cut [s]
  double cpu_seconds;  // process CPU time per cut [s] (the VM is shared: this is the fair figure)
};
std::vector<Row> g_rows;

JointSetSettings set(double dip, double dd, double spacing) {
  JointSetSettings j;
  j.dip = dip;
  j.dip_direction = dd;
  j.spacing = spacing;
  j.origin = Vec3(0.123, 0.456, 0.789);
  return j;
}

ModelSettings cube(bool oblique, double target_blocks) {
  ModelSettings s;
  s.domain.max = Vec3(100, 100, 100);
  // Orthogonal: N = (100 / s)^3. Oblique sets give fewer blocks per plane triple (each set's spacing
  // is measured along its normal); the factor 0.98 was calibrated once so N is close to the target.
  const double spacing = 100.0 / std::cbrt(target_blocks) * (oblique ? 0.98 : 1.0);
  if (oblique) s.joint_sets = {set(80, 20, spacing), set(70, 140, spacing), set(30, 260, spacing)};
  else s.joint_sets = {set(90, 90, spacing), set(90, 0, spacing), set(0, 0, spacing)};
  return s;
}

void run(benchmark::State& state, const ModelSettings& s, const std::string& name) {
  std::size_t n = 0;
  double total = 0.0, cpu = 0.0;
  int iters = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    Model m = cut(s, 1);
    cpu += double(std::clock() - c0) / CLOCKS_PER_SEC;
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++iters;
    n = m.blocks.size();
    benchmark::DoNotOptimize(m.blocks.data());
  }
  state.counters["blocks"] = double(n);
  state.counters["cpu_us_per_block"] = 1e6 * cpu / iters / double(n);
  // Google Benchmark may call this function several times while it sizes the run: keep the last.
  for (Row& r : g_rows)
    if (r.name == name && r.blocks == n) {
      r = {name, n, total / iters, cpu / iters};
      return;
    }
  g_rows.push_back({name, n, total / iters, cpu / iters});
}

void BM_CutOrthogonal(benchmark::State& state) { run(state, cube(false, double(state.range(0))), "orthogonal"); }
void BM_CutOblique(benchmark::State& state) { run(state, cube(true, double(state.range(0))), "oblique"); }
void BM_CutDfn(benchmark::State& state) {
  ModelSettings s = cube(false, 1000);
  DfnSettings d;
  d.p32 = 0.01 * double(state.range(0));
  d.radius_min = 2.0;
  d.radius_max = 20.0;
  s.dfn = {d};
  run(state, s, "dfn");
}

BENCHMARK(BM_CutOrthogonal)
    ->Arg(1000)
    ->Arg(3000)
    ->Arg(10000)
    ->Arg(30000)
    ->Arg(100000)
    ->Arg(300000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CutOblique)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CutDfn)->Arg(1)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  std::string csv;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--csv=", 0) == 0) csv = a.substr(6);
    else args.push_back(argv[i]);
  }
  int n = int(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "case,blocks,wall_seconds,cpu_seconds\n";
    for (const Row& r : g_rows) out << r.name << "," << r.blocks << "," << r.seconds << "," << r.cpu_seconds << "\n";
  }
  return 0;
}
