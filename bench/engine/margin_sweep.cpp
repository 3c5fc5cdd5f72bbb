// Accuracy against cost of the normal-margin tolerance (ContactModelSettings::normal_margin_tolerance) on
// freshly cut rock masses of n^3 unit cubes (tests/support/rock_mass.hpp: bottom layer fixed, joints
// kn = 1e10 Pa/m, phi 30 deg) relaxing under gravity with the geometry update distance d = 1 mm to the
// unbalanced-force ratios 2e-5 / 2e-6. Closed form (as in tests/engine/test_geometry_update.cpp): each
// horizontal joint with j free blocks above carries F = j m g on 1 m^2 and stores F^2 / (2 kn); vertical
// joints and the edge and corner contacts carry nothing (scenes::rock_mass_closed_form_energy). Writes margin_tolerance.csv and .png to the folder
// given as the first argument (default "accuracy_out").
//   engine_margin_sweep [out_dir] [largest n] [tolerance [d]]   (a tolerance: only that one, only the largest
//                                                             mass; d the update distance [m], default 1e-3)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "io/chart.hpp"
#include "io/csv.hpp"
#include "support/rock_mass.hpp"

using namespace talus;
using namespace talus::engine;

namespace {

constexpr double kDensity = 2600.0;  // [kg/m^3]

struct MarginResult {
  double energy_error = 0.0;  ///< |E - closed form| / closed form [-]
  double joint_error = 0.0;   ///< worst |F - (n - 1) m g| / ((n - 1) m g) over the lowest horizontal joints [-]
  double steps = 0.0, wall = 0.0;
  double pair_tests_per_step = 0.0;
  bool converged = false;
};

MarginResult relax(int n, double tolerance, double update_distance) {
  scenes::RockMassScene scene = scenes::rock_mass_scene(n, kDensity);
  World& w = scene.world;
  ContactModelSettings cs = scenes::rock_mass_contacts(update_distance);
  cs.normal_margin_tolerance = tolerance;
  ContactModel* c = install_contacts(w, cs);
  const auto t0 = std::chrono::steady_clock::now();
  const RunReport rep = run(w, scenes::rock_mass_relaxation(100000));
  MarginResult r;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = double(rep.steps);
  r.converged = rep.converged;
  r.pair_tests_per_step = double(c->counters().pairs_tested) / std::max(1.0, r.steps);
  const double closed = scenes::rock_mass_closed_form_energy(n, kDensity, cs.joint.normal_stiffness);
  r.energy_error = std::abs(c->elastic_energy() - closed) / closed;
  const auto joint_force = scenes::lowest_joint_forces(c->sub_contacts());
  const double expected = (n - 1) * kDensity * 9.81;
  r.joint_error = joint_force.size() == std::size_t(n * n) ? 0.0 : 1.0;  // a missing joint is a 100 % error
  for (const auto& [pair, f] : joint_force) r.joint_error = std::max(r.joint_error, std::abs(f - expected) / expected);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "accuracy_out";
  const int largest = argc > 2 ? std::atoi(argv[2]) : 10;
  std::filesystem::create_directories(out);
  io::CsvTable t({"n", "tolerance", "steps", "wall_s", "ms_per_step", "pair_tests_per_step", "energy_error",
                  "joint_error", "converged"});
  // One series per tolerance through the mass sizes: the lowest and leftmost series is the best trade.
  std::vector<double> tolerances = {1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3};
  std::vector<int> sizes = {3, 6};
  if (largest > 6) sizes.push_back(largest);
  if (argc > 3) tolerances = {std::atof(argv[3])}, sizes = {largest};
  const double update_distance = argc > 4 ? std::atof(argv[4]) : 1e-3;
  io::Chart chart;
  chart.title =
      "Cut masses (3^3, 6^3, " + std::to_string(sizes.back()) + "^3) relaxing, d = 1 mm: normal-margin tolerance";
  chart.x_label = "wall time to converge [s] (cost)";
  chart.y_label = "worst lowest-joint force error [-]";
  chart.log_x = chart.log_y = true;
  for (double tol : tolerances) {
    char label[32];
    std::snprintf(label, sizeof label, "tolerance %.0e", tol);
    chart.series.push_back({label, {}, {}, io::ChartSeries::Style::LinesPoints});
  }
  for (int n : sizes) {
    for (std::size_t i = 0; i < tolerances.size(); ++i) {
      const double tol = tolerances[i];
      const MarginResult r = relax(n, tol, update_distance);
      t.add_row({double(n), tol, r.steps, r.wall, 1e3 * r.wall / std::max(1.0, r.steps), r.pair_tests_per_step,
                 r.energy_error, r.joint_error, r.converged ? 1.0 : 0.0});
      chart.series[i].x.push_back(r.wall);
      chart.series[i].y.push_back(std::max(r.joint_error, 1e-9));
      std::printf(
          "n %2d d %.0e tol %.0e: %6.0f steps %7.2f s (%.3f ms/step) %9.1f pair tests/step, energy error %.2e, joint "
          "error %.2e%s\n",
          n, update_distance, tol, r.steps, r.wall, 1e3 * r.wall / std::max(1.0, r.steps), r.pair_tests_per_step,
          r.energy_error, r.joint_error, r.converged ? "" : " (not converged)");
      std::fflush(stdout);
    }
  }
  t.write(out / "margin_tolerance.csv");
  if (auto w = io::write_chart_png(chart, out / "margin_tolerance.png")) std::printf("warning: %s\n", w->c_str());
  return 0;
}
