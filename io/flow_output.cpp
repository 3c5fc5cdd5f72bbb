#include "io/flow_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/version.hpp"
#include "io/atomic_file.hpp"
#include "io/chart.hpp"
#include "io/hdf5.hpp"

namespace talus::io {

namespace {

struct Field {
  std::string name, unit;
  int components = 1;
  std::vector<double> values;
};

/// The head field shown as "head": the face solve, else the x-gradient solve of the tensor.
const std::vector<double>* main_head(const flow::FlowRun& r) {
  if (r.faces) return &r.faces->head;
  if (r.tensor) return &r.tensor->heads[0];
  return nullptr;
}

std::vector<Field> node_fields(const flow::FlowRun& r, const flow::Fluid& fl) {
  std::vector<Field> out;
  const flow::Discretisation& d = r.disc;
  if (r.faces) {
    out.push_back({"head", "m", 1, r.faces->head});
    Field p{"pressure", "Pa", 1, r.faces->head};
    for (std::size_t i = 0; i < d.nodes(); ++i) p.values[i] = fl.rho_g() * (p.values[i] - d.node_xyz[3 * i + 2]);
    out.push_back(std::move(p));
  }
  if (r.tensor)
    for (int g = 0; g < 3; ++g) out.push_back({std::string("head_gradient_") + "xyz"[g], "m", 1, r.tensor->heads[g]});
  return out;
}

std::vector<Field> element_fields(const flow::FlowRun& r) {
  const flow::Discretisation& d = r.disc;
  const std::size_t m = d.elements();
  std::vector<Field> out;
  Field b{"aperture", "m", 1, std::vector<double>(m)}, t{"transmissivity", "m^2/s", 1, r.transmissivity};
  for (std::size_t e = 0; e < m; ++e) b.values[e] = r.apertures.hydraulic[d.element_fracture[e]];
  if (const std::vector<double>* h = main_head(r)) {
    const std::vector<double> q = flow::element_flux(d, r.transmissivity, *h);
    const bool mesh = d.method == flow::Method::Mesh;
    Field flux{"flux", mesh ? "m^2/s" : "m^3/s", mesh ? 3 : 1, q};
    Field v{"velocity", "m/s", mesh ? 3 : 1, q};
    for (std::size_t e = 0; e < m; ++e)
      for (int c = 0; c < v.components; ++c)
        v.values[e * v.components + c] /= b.values[e] * (mesh ? 1.0 : d.element_size[e]);
    out.push_back(std::move(flux));
    out.push_back(std::move(v));
  }
  out.push_back(std::move(b));
  out.push_back(std::move(t));
  return out;
}

}  // namespace

void write_flow_results(const std::filesystem::path& dir, const std::string& stem, const flow::FlowRun& r,
                        const flow::Fluid& fluid, const std::string& case_name) {
  const flow::Discretisation& d = r.disc;
  const std::size_t n = d.nodes(), m = d.elements(), k = std::size_t(d.nodes_per_element);
  const std::filesystem::path h5path = dir / (stem + ".h5"), xdmf = dir / (stem + ".xdmf");
  const std::vector<Field> nf = node_fields(r, fluid), ef = element_fields(r);
  std::vector<std::int32_t> source(m), network(m);
  for (std::size_t e = 0; e < m; ++e) {
    network[e] = d.element_fracture[e];
    source[e] = r.network.fractures[d.element_fracture[e]].source;
  }
  {
    h5::File f = h5::File::create(h5path);
    f.set_attribute("talus_version", kVersion);
    f.set_attribute("case", case_name);
    f.set_attribute("discretisation", d.method == flow::Method::Mesh ? "mesh" : "graph");
    f.write("flow/nodes", std::span<const double>(d.node_xyz), {n, 3});
    f.set_attribute("unit", "m", "flow/nodes");
    f.write("flow/elements", std::span<const std::int32_t>(d.element_nodes), {m, k});
    f.write("flow/element/fracture", std::span<const std::int32_t>(source), {m});
    f.write("flow/element/network_fracture", std::span<const std::int32_t>(network), {m});
    for (const Field& x : nf) {
      f.write("flow/node/" + x.name, std::span<const double>(x.values), {n});
      f.set_attribute("unit", x.unit, "flow/node/" + x.name);
    }
    for (const Field& x : ef) {
      h5::Dims dims{m};
      if (x.components == 3) dims.push_back(3);
      f.write("flow/element/" + x.name, std::span<const double>(x.values), dims);
      f.set_attribute("unit", x.unit, "flow/element/" + x.name);
    }
    f.close();
  }
  const std::string h5 = h5path.filename().string();
  std::ostringstream x;
  auto item = [&](const std::string& dims, bool is_int, const std::string& path) {
    x << "        <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << (is_int ? "Int" : "Float")
      << "\" Precision=\"" << (is_int ? 4 : 8) << "\" Format=\"HDF\">" << h5 << ":" << path << "</DataItem>\n";
  };
  auto attribute = [&](const std::string& name, bool cell, std::size_t count, int comps, bool is_int,
                       const std::string& path) {
    x << "      <Attribute Name=\"" << name << "\" AttributeType=\"" << (comps == 3 ? "Vector" : "Scalar")
      << "\" Center=\"" << (cell ? "Cell" : "Node") << "\">\n";
    item(std::to_string(count) + (comps == 3 ? " 3" : ""), is_int, path);
    x << "      </Attribute>\n";
  };
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  x << "    <Grid Name=\"" << (d.method == flow::Method::Mesh ? "fracture_mesh" : "fracture_graph")
    << "\" GridType=\"Uniform\">\n";
  if (d.method == flow::Method::Mesh)
    x << "      <Topology TopologyType=\"Triangle\" NumberOfElements=\"" << m << "\">\n";
  else x << "      <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"" << m << "\">\n";
  item(std::to_string(m) + " " + std::to_string(k), true, "/flow/elements");
  x << "      </Topology>\n      <Geometry GeometryType=\"XYZ\">\n";
  item(std::to_string(n) + " 3", false, "/flow/nodes");
  x << "      </Geometry>\n";
  for (const Field& f : nf) attribute(f.name, false, n, 1, false, "/flow/node/" + f.name);
  attribute("fracture", true, m, 1, true, "/flow/element/fracture");
  for (const Field& f : ef) attribute(f.name, true, m, f.components, false, "/flow/element/" + f.name);
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  write_file_atomic(xdmf, x.str());
}

std::optional<std::string> write_network_png(const flow::FlowRun& r, const std::filesystem::path& png) {
  const std::string what = "chart '" + png.filename().string() + "' not drawn: ";
  const std::vector<double>* h = main_head(r);
  if (!h || r.network.fractures.empty()) return what + "no flow solution";
  const flow::Discretisation& d = r.disc;
  // Mean flux per unit width of each fracture [m^2/s]: area-weighted |q| (mesh), sum |Q| / sum w (graph).
  const std::vector<double> q = flow::element_flux(d, r.transmissivity, *h);
  const std::size_t nf = r.network.fractures.size();
  std::vector<double> num(nf, 0.0), den(nf, 0.0);
  for (std::size_t e = 0; e < d.elements(); ++e) {
    const int f = d.element_fracture[e];
    const double mag = d.method == flow::Method::Mesh
        ? std::sqrt(q[3 * e] * q[3 * e] + q[3 * e + 1] * q[3 * e + 1] + q[3 * e + 2] * q[3 * e + 2])
        : std::abs(q[e]);
    num[f] += mag * (d.method == flow::Method::Mesh ? d.element_size[e] : 1.0);
    den[f] += d.element_size[e];
  }
  double lo = 1e300, hi = -1e300;
  std::vector<double> value(nf, std::nan(""));
  for (std::size_t f = 0; f < nf; ++f)
    if (den[f] > 0 && num[f] > 0) {
      value[f] = std::log10(num[f] / den[f]);
      lo = std::min(lo, value[f]);
      hi = std::max(hi, value[f]);
    }
  if (!(hi >= lo)) return what + "no fracture carries flow";
  lo = std::max(lo, hi - 8.0);  // eight decades of colour
  if (hi - lo < 1e-9) hi = lo + 1.0;
  auto colour = [&](double v) {  // viridis-like ramp
    static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    const double s = std::clamp((v - lo) / (hi - lo), 0.0, 1.0) * 4.0;
    const int i = std::min(3, int(s));
    const double t = s - i;
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", int(stops[i][0] + t * (stops[i + 1][0] - stops[i][0])),
                  int(stops[i][1] + t * (stops[i + 1][1] - stops[i][1])),
                  int(stops[i][2] + t * (stops[i + 1][2] - stops[i][2])));
    return std::string(buf);
  };
  const std::filesystem::path target = std::filesystem::absolute(png);
  std::filesystem::path script = target;
  script.replace_extension(".gp");
  const std::filesystem::path tmp = temporary_path(target);
  std::ostringstream gp;
  gp.precision(9);
  const Vec3 a = r.network.lo, b = r.network.hi;
  // A picture of more polygons shows no more: draw the kMaxDrawn fractures carrying most flow.
  constexpr std::size_t kMaxDrawn = 3000;
  std::vector<std::size_t> order(nf);
  for (std::size_t f = 0; f < nf; ++f) order[f] = f;
  if (nf > kMaxDrawn) {
    auto key = [&](std::size_t f) { return std::isnan(value[f]) ? -1e300 : value[f]; };
    std::partial_sort(order.begin(), order.begin() + kMaxDrawn, order.end(),
                      [&](std::size_t x, std::size_t y) { return key(x) > key(y); });
    order.resize(kMaxDrawn);
  }
  const std::string which = nf > kMaxDrawn
      ? "the " + std::to_string(kMaxDrawn) + " of " + std::to_string(nf) + " fractures with most flow"
      : "fracture network";
  gp << "# Drawn by Talus; redraw with: gnuplot " << script.filename().string() << "\n"
     << "set terminal pngcairo size 1000,800 noenhanced\nset output '" << tmp.string() << "'\n"
     << "set title '" << which << " coloured by log10 of the mean flux per unit width [m^2/s]; grey: no flow'\n"
     << "set xyplane relative 0\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]'\nset view 62,32\nset view "
        "equal xyz\n"
     << "set xrange [" << a.x() << ":" << b.x() << "]\nset yrange [" << a.y() << ":" << b.y() << "]\n"
     << "set zrange [" << a.z() << ":" << b.z() << "]\nset cbrange [" << lo << ":" << hi << "]\n"
     << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n";
  for (std::size_t f : order) {
    gp << "set object " << f + 1 << " polygon from ";
    const std::vector<Vec3>& p = r.network.fractures[f].polygon;
    for (std::size_t v = 0; v <= p.size(); ++v)
      gp << (v ? " to " : "") << p[v % p.size()].x() << "," << p[v % p.size()].y() << "," << p[v % p.size()].z();
    gp << " fc rgb '" << (std::isnan(value[f]) ? std::string("#b0b0b0") : colour(value[f]))
       << "' fs solid 0.85 border lc rgb '#303030' lw 0.5\n";
  }
  gp << "$cb << EOD\n"
     << a.x() << " " << a.y() << " " << a.z() << " " << lo << "\n"
     << a.x() << " " << a.y() << " " << a.z() << " " << hi << "\nEOD\n"
     << "splot $cb using 1:2:3:4 with points pt 0 lc palette notitle\nset output\n";
  write_file_atomic(script, gp.str());
  return run_gnuplot(script, tmp, target, what);
}

}  // namespace talus::io
