// Speed against accuracy of the explicit scheme, and where it fails. Writes CSV + PNG (gnuplot) to the
// folder given as the first argument (default "accuracy_out"):
//   slide_dt.csv/.png      inclined-plane sliding (psi 30, phi 20, 1 s): displacement error vs cost over
//                          the time-step fraction (dt / automatic critical estimate), and vs contact damping
//   column.csv/.png        3-block column relaxation: joint-stress error and steps to converge over local
//                          damping alpha and time-step fraction
//   stability.csv/.png     block on a plate: outcome over dt / dt_true (dt_true = 2 sqrt(m / (kn A))):
//                          stable, or stopped by the instability check (and after how many steps)
// Usage: engine_accuracy [out_dir]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "support/engine_scenes.hpp"
#include "core/error.hpp"
#include "io/chart.hpp"
#include "io/csv.hpp"

using namespace talus;
using namespace talus::engine;
using namespace talus::engine::testing;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

MechanicsSettings dynamic_run(double time, double dt) {
  MechanicsSettings m;
  m.mode = RunMode::Dynamic;
  m.time = time;
  m.damping = DampingKind::None;
  m.local_damping = 0.0;
  m.dt = dt;
  return m;
}

struct SlideResult {
  double error = 0, steps = 0, wall = 0;
  bool failed = false;
};

SlideResult slide(double fraction, double zeta) {
  SlopeScene s = slope_scene(30.0, 20.0, 1.0, 1.0, zeta);
  CriticalStep crit;
  const double dt = fraction * choose_time_step(s.world, MechanicsSettings{}, crit) / MechanicsSettings{}.dt_safety;
  SlideResult r;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    run(s.world, dynamic_run(1.0, dt));
  } catch (const NumericalError&) {
    r.failed = true;
  }
  r.wall = seconds_since(t0);
  r.steps = double(s.world.steps());
  const double t = s.world.time();
  const double a = 9.81 * (std::sin(deg2rad(30.0)) - std::cos(deg2rad(30.0)) * std::tan(deg2rad(20.0)));
  const double expected = 0.5 * a * t * t;
  r.error = r.failed ? std::nan("") : std::abs(s.world.displacement(s.block).dot(s.down_slope) - expected) / expected;
  return r;
}

struct ColumnResult {
  double error = 0, steps = 0;
  bool converged = false;
};

ColumnResult column(double alpha, double fraction) {
  World w(Vec3(0, 0, -9.81));
  BodyDefinition base;
  base.shape = blocks::Polyhedron::box(Vec3(-1, -1, -1), Vec3(1, 1, 0));
  base.fixed = true;
  w.add_body(base);
  for (int k = 0; k < 3; ++k) {
    BodyDefinition d;
    d.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, k), Vec3(0.5, 0.5, k + 1));
    w.add_body(d);
  }
  ContactModel* c = install_contacts(w, contact_settings(1e9, 1e9, 30.0));
  MechanicsSettings m;
  m.initialisation = Initialisation::None;  // the relaxation of the documented figures: gravity at once
  m.local_damping = alpha;
  m.dt_safety = std::min(1.0, fraction);
  if (fraction > 1.0) {
    CriticalStep crit;
    m.dt = fraction * choose_time_step(w, MechanicsSettings{}, crit) / MechanicsSettings{}.dt_safety;
  }
  m.ratio_max = 1e-6;
  m.ratio_mean = 1e-7;
  m.max_steps = 100000;
  ColumnResult r;
  try {
    const RunReport rep = run(w, m);
    r.converged = rep.converged;
  } catch (const NumericalError&) {
    r.steps = double(w.steps());
    r.error = std::nan("");
    return r;
  }
  r.steps = double(w.steps());
  // Error of the bottom joint's normal stress against 3 rho g a.
  double f = 0;
  for (std::size_t s = 0; s < c->sub_contacts().size(); ++s)
    if (c->sub_contacts().a[s] == 0) f += c->sub_contacts().normal_force[s];
  const double expected = 3 * 2600.0 * 9.81;
  r.error = std::abs(f - expected) / expected;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "accuracy_out";
  std::filesystem::create_directories(out);

  // 1. Sliding block: error vs cost over the step fraction (zeta 0.2) and over contact damping (fraction 0.5).
  io::CsvTable slide_t({"dt_fraction", "contact_damping", "steps", "wall_s", "rel_error", "failed"});
  io::Chart sc;
  sc.title = "Block sliding on a 30 deg plane (phi 20 deg, 1 s): error vs cost";
  sc.x_label = "steps (cost)";
  sc.y_label = "relative displacement error [-]";
  sc.log_x = sc.log_y = true;
  for (double zeta : {0.0, 0.05, 0.2, 0.5}) {
    io::ChartSeries series{
        "contact damping " + std::to_string(zeta).substr(0, 4), {}, {}, io::ChartSeries::Style::LinesPoints};
    for (double f : {0.05, 0.1, 0.2, 0.35, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0}) {
      const SlideResult r = slide(f, zeta);
      slide_t.add_row({f, zeta, r.steps, r.wall, r.error, r.failed ? 1.0 : 0.0});
      if (!r.failed) {
        series.x.push_back(r.steps);
        series.y.push_back(std::max(r.error, 1e-7));
      }
      std::printf("slide zeta %.2f fraction %.2f: steps %.0f error %.3g%s\n", zeta, f, r.steps, r.error,
                  r.failed ? " (instability detected)" : "");
    }
    sc.series.push_back(series);
  }
  slide_t.write(out / "slide_dt.csv");
  if (auto w = io::write_chart_png(sc, out / "slide_dt.png")) std::printf("warning: %s\n", w->c_str());

  // 2. Column relaxation: cost (steps to converge) and stress error over local damping and step fraction.
  io::CsvTable col_t({"local_damping", "dt_fraction", "steps", "rel_error", "converged"});
  io::Chart cc;
  cc.title = "Column of 3 blocks relaxing to ratio 1e-6: steps to converge";
  cc.x_label = "local damping alpha [-]";
  cc.y_label = "steps";
  cc.log_y = true;
  for (double f : {0.25, 0.5, 1.0, 2.0}) {
    io::ChartSeries series{
        "dt fraction " + std::to_string(f).substr(0, 4), {}, {}, io::ChartSeries::Style::LinesPoints};
    for (double alpha : {0.1, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95}) {
      const ColumnResult r = column(alpha, f);
      col_t.add_row({alpha, f, r.steps, r.error, r.converged ? 1.0 : 0.0});
      if (r.converged) {
        series.x.push_back(alpha);
        series.y.push_back(r.steps);
      }
      std::printf("column alpha %.2f fraction %.2f: steps %.0f error %.3g %s\n", alpha, f, r.steps, r.error,
                  r.converged ? "" : "(not converged)");
    }
    cc.series.push_back(series);
  }
  col_t.write(out / "column.csv");
  if (auto w = io::write_chart_png(cc, out / "column.png")) std::printf("warning: %s\n", w->c_str());

  // 3. Stability map: block resting on a plate, undamped, 0.5 s, over dt / dt_true.
  io::CsvTable st({"dt_over_true_critical", "dt_over_estimate", "outcome", "steps_until_stop"});
  io::ChartSeries stable{"stable (ran 0.5 s)", {}, {}, io::ChartSeries::Style::Points};
  io::ChartSeries caught{"instability detected (exit 3): steps until stop", {}, {}, io::ChartSeries::Style::Points};
  for (double ratio = 0.25; ratio <= 3.01; ratio += 0.125) {
    SlopeScene s = slope_scene(0.0, 30.0, 1.0, 1.0, 0.0);
    s.world.set_velocity(s.block, Vec3(0, 0, -1e-3));
    const double dt_true = 2.0 * std::sqrt(s.mass / 1e9);
    CriticalStep crit;
    choose_time_step(s.world, MechanicsSettings{}, crit);
    int outcome = 0;
    try {
      run(s.world, dynamic_run(0.5, ratio * dt_true));
    } catch (const NumericalError&) {
      outcome = 1;
    }
    st.add_row({ratio, ratio * dt_true / crit.dt, double(outcome), double(s.world.steps())});
    (outcome ? caught : stable).x.push_back(ratio);
    (outcome ? caught : stable).y.push_back(outcome ? double(s.world.steps()) : 1.0);
    std::printf("stability dt/dt_true %.3f (dt/estimate %.2f): %s after %lld steps\n", ratio, ratio * dt_true / crit.dt,
                outcome ? "DETECTED" : "stable", static_cast<long long>(s.world.steps()));
  }
  st.write(out / "stability.csv");
  io::Chart sm;
  sm.title = "Stability map: block on a plate (kn 1e9 Pa/m), dt / (2 sqrt(m / kn A))";
  sm.x_label = "dt / dt_true_critical [-]";
  sm.y_label = "steps until the run stopped (stable runs: 1)";
  sm.log_y = true;
  sm.series = {stable, caught};
  if (auto w = io::write_chart_png(sm, out / "stability.png")) std::printf("warning: %s\n", w->c_str());
  return 0;
}
