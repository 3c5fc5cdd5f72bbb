// Studies behind docs/performance/flow.md, each writing CSV + PNG into the current folder:
//   flow_study scaling      time and memory of the conforming mesh (meshed + solved) and of the graph
//                           against unknowns, with log-log slopes; CG against CHOLMOD on the same systems
//   flow_study convergence  error of the mesh model against element size and of the graph models
//                           against the mesh, as error against unknowns and against solve time
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "core/timer.hpp"
#include "io/chart.hpp"
#include "io/csv.hpp"
#include "scenes.hpp"

using namespace talus;
using namespace talus::flow;

namespace {

/// CPU seconds of this process (all threads): the measure that survives a shared machine.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

/// Least-squares slope of log y against log x.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a, sy += b, sxx += a * a, sxy += a * b;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void warn(const std::optional<std::string>& w) {
  if (w) std::cerr << "warning: " << *w << "\n";
}

int scaling() {
  const std::vector<blocks::Fracture> fr = bench::dfn(0.3);
  io::CsvTable t({"element_size_m", "unknowns", "mesh_s", "solve_s", "total_s", "cpu_s", "mesh_cpu_s", "solve_cpu_s",
                  "peak_rss_mb", "cg_solve_s", "cg_cpu_s", "cg_iterations"});
  std::vector<double> n, total, cgt, cgn;
  const double base = peak_rss_mb();
  for (double h : {4.0, 2.8, 2.0, 1.4, 1.0, 0.75, 0.5}) {
    FlowSettings s = bench::x_gradient("mesh", h);
    double cpu = cpu_seconds();
    const FlowRun r = run_flow(fr, Vec3::Zero(), Vec3::Constant(100.0), s, 1);
    cpu = cpu_seconds() - cpu;
    const double rss = peak_rss_mb() - base;
    double cg_s = NAN, cg_cpu = NAN, cg_it = NAN;
    if (r.unknowns <= 300'000) {  // CG on the same system, for the A/B ratio
      s.solver = "cg";
      const FlowRun c = run_flow(fr, Vec3::Zero(), Vec3::Constant(100.0), s, 1);
      cg_cpu = c.solve_cpu_s;
      cg_s = c.solve_s, cg_it = c.faces->report.iterations;
      cgn.push_back(double(c.unknowns)), cgt.push_back(cg_cpu);
    }
    t.add_row({h, double(r.unknowns), r.discretise_s, r.solve_s, r.discretise_s + r.solve_s, cpu, r.discretise_cpu_s,
               r.solve_cpu_s, rss, cg_s, cg_cpu, cg_it});
    n.push_back(double(r.unknowns));
    total.push_back(cpu);
    std::printf(
        "mesh h %.2f m: %ld unknowns, wall mesh %.2f s solve %.2f s (%s), CPU %.2f s (mesh %.2f, solve %.2f), "
        "peak RSS +%.0f MB (%.0f B/unknown); CG solve CPU %.2f s (%g it)\n",
        h, r.unknowns, r.discretise_s, r.solve_s, r.solver.c_str(), cpu, r.discretise_cpu_s, r.solve_cpu_s, rss,
        rss * 1048576.0 / double(r.unknowns), cg_cpu, cg_it);
    std::fflush(stdout);
  }
  t.write("flow_scaling_mesh.csv");
  std::printf("mesh: log-log slope of time against unknowns %.2f\n", loglog_slope(n, total));
  io::CsvTable g({"p32", "discs", "unknowns", "network_s", "graph_s", "solve_s", "total_s", "cpu_s", "cg_iterations"});
  std::vector<double> gn, gt;
  for (double p32 : {0.2, 0.35, 0.5, 0.7, 1.0}) {
    const std::vector<blocks::Fracture> d = bench::dfn(p32);
    double cpu = cpu_seconds();
    const FlowRun r = run_flow(d, Vec3::Zero(), Vec3::Constant(100.0), bench::x_gradient("graph"), 1);
    cpu = cpu_seconds() - cpu;
    const double tot = r.network_s + r.discretise_s + r.solve_s;
    g.add_row({p32, double(d.size()), double(r.unknowns), r.network_s, r.discretise_s, r.solve_s, tot, cpu,
               double(r.faces->report.iterations)});
    gn.push_back(double(r.unknowns));
    gt.push_back(cpu);
    std::printf(
        "graph p32 %.2f: %zu discs, %ld unknowns, wall network %.2f s graph %.2f s solve %.2f s, CPU %.2f s "
        "(%d it)\n",
        p32, d.size(), r.unknowns, r.network_s, r.discretise_s, r.solve_s, cpu, r.faces->report.iterations);
  }
  g.write("flow_scaling_graph.csv");
  std::printf("graph: log-log slope of time against unknowns %.2f\n", loglog_slope(gn, gt));
  io::Chart c;
  c.title = "flow: CPU time of network + discretisation + solve";
  c.x_label = "unknowns";
  c.y_label = "CPU time [s]";
  c.log_x = c.log_y = true;
  c.series.push_back({"mesh, CHOLMOD (slope " + std::to_string(loglog_slope(n, total)).substr(0, 4) + ")", n,
                      total, io::ChartSeries::Style::LinesPoints});
  if (cgn.size() > 1)
    c.series.push_back({"mesh, CG (solve only)", cgn, cgt, io::ChartSeries::Style::LinesPoints});
  c.series.push_back({"graph, CG (slope " + std::to_string(loglog_slope(gn, gt)).substr(0, 4) + ")", gn, gt,
                      io::ChartSeries::Style::LinesPoints});
  warn(io::write_chart_png(c, "flow_scaling.png"));
  return 0;
}

int convergence() {
  const std::vector<blocks::Fracture> fr = bench::angled_network();
  const Vec3 lo = Vec3::Zero(), hi = Vec3::Constant(10.0);
  const double href = 0.025;
  const FlowRun ref = run_flow(fr, lo, hi, bench::x_gradient("mesh", href), 1);
  const double qref = ref.faces->inflow;
  std::printf("reference: h %.3f m, %ld unknowns, Q %.12e m^3/s\n", href, ref.unknowns, qref);
  // model: 0 mesh, 1 graph (Delaunay pipes), 2 graph (complete); times are process CPU seconds.
  io::CsvTable t({"model", "element_size_m", "unknowns", "q_m3s", "relative_error", "solve_cpu_s", "total_cpu_s"});
  std::vector<double> n, e, ts;
  for (double h : {1.6, 1.0, 0.6, 0.4, 0.25, 0.16, 0.1, 0.06}) {
    const FlowRun r = run_flow(fr, lo, hi, bench::x_gradient("mesh", h), 1);
    const double err = std::abs(r.faces->inflow / qref - 1.0);
    t.add_row({0, h, double(r.unknowns), r.faces->inflow, err, r.solve_cpu_s, r.discretise_cpu_s + r.solve_cpu_s});
    n.push_back(double(r.unknowns)), e.push_back(err), ts.push_back(r.solve_cpu_s + r.discretise_cpu_s);
    std::printf("mesh h %.3f: %ld unknowns, error %.3e, mesh+solve %.4f s wall, %.4f s CPU\n", h, r.unknowns, err,
                r.solve_s + r.discretise_s, r.solve_cpu_s + r.discretise_cpu_s);
  }
  io::Chart c, d;
  c.title = "flow: error of Q, 9 fractures at angles";
  c.x_label = "unknowns";
  c.y_label = "|Q / Q_ref - 1|";
  d.title = "flow: error of Q against CPU time";
  d.x_label = "CPU time [s]";
  d.y_label = "|Q / Q_ref - 1|";
  c.log_x = c.log_y = d.log_x = d.log_y = true;
  c.series.push_back({"mesh (slope " + std::to_string(loglog_slope(n, e)).substr(0, 5) + ")", n, e,
                      io::ChartSeries::Style::LinesPoints});
  d.series.push_back({"mesh", ts, e, io::ChartSeries::Style::LinesPoints});
  std::printf("mesh: log-log slope of error against unknowns %.2f\n", loglog_slope(n, e));
  for (const char* edges : {"delaunay", "complete"}) {
    FlowSettings s = bench::x_gradient("graph");
    s.graph_edges = edges;
    const FlowRun r = run_flow(fr, lo, hi, s, 1);
    const double err = std::abs(r.faces->inflow / qref - 1.0);
    t.add_row({std::string(edges) == "delaunay" ? 1.0 : 2.0, 0.0, double(r.unknowns), r.faces->inflow, err,
               r.solve_cpu_s, r.discretise_cpu_s + r.solve_cpu_s});
    c.series.push_back({std::string("graph, ") + edges, {double(r.unknowns)}, {err}, io::ChartSeries::Style::Points});
    d.series.push_back(
        {std::string("graph, ") + edges, {r.solve_cpu_s + r.discretise_cpu_s}, {err}, io::ChartSeries::Style::Points});
    std::printf("graph %s: %ld unknowns, error %.3e, graph+solve %.5f s CPU\n", edges, r.unknowns, err,
                r.solve_cpu_s + r.discretise_cpu_s);
  }
  t.write("flow_convergence.csv");
  warn(io::write_chart_png(c, "flow_convergence_unknowns.png"));
  warn(io::write_chart_png(d, "flow_convergence_time.png"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "scaling") return scaling();
  if (mode == "convergence") return convergence();
  std::cerr << "usage: flow_study scaling|convergence   (writes CSV + PNG into the current folder)\n";
  return 2;
}
