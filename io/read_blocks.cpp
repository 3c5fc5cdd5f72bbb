// Case reader for the sections owned by blocks/: [domain] (with [domain.tunnel]), the geometry and
// strength-override keys of every [[joint_set]], [[fracture]] (discs, polygons, CSV import), [dfn] or
// [[dfn]], [cut]. Every key is documented in docs/cases/blocks.md.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/csv.hpp"
#include "io/read_sections.hpp"

namespace talus::io {

namespace {

using namespace talus::blocks;

const Range kDip = Range::closed(0.0, 90.0);
const Range kAzimuth = Range::half_open(0.0, 360.0);

void read_domain(CaseTable& d, DomainSettings& out) {
  out.type = d.choice("type", "box", {"box", "slope", "prism", "tunnel"});
  if (out.type == "prism") {
    out.section = d.vec3s("section", 3);
    out.extrusion = d.vec3("extrusion");
    if (!(out.extrusion.norm() > 0)) throw d.error("extrusion", "expected a non-zero vector [m]");
    return;
  }
  out.min = d.vec3("min");
  out.max = d.vec3("max");
  for (int k = 0; k < 3; ++k)
    if (!(out.max[k] > out.min[k]))
      throw d.error(
          "max",
          "the domain box is degenerate: max must exceed min in x, y and z (coordinate " + std::to_string(k) + ")");
  const Vec3 centre = 0.5 * (out.min + out.max);
  if (out.type == "slope") {
    out.face_dip = d.number("face_dip", 60.0, Range::open(0.0, 90.0));
    out.face_dip_direction = d.number("face_dip_direction", 0.0, kAzimuth);
    out.face_point = d.vec3("face_point", centre);
    out.upper_dip = d.number("upper_dip", 0.0, Range::half_open(0.0, 90.0));
    out.upper_dip_direction = d.number("upper_dip_direction", 0.0, kAzimuth);
    out.upper_point = d.vec3("upper_point", Vec3(centre.x(), centre.y(), out.max.z()));
    if (d.has("toe_elevation")) {
      out.toe_elevation = d.number("toe_elevation", Range::closed(out.min.z(), out.max.z()));
    }
  }
  if (out.type == "tunnel") {
    std::optional<CaseTable> t = d.table("tunnel");
    if (!t) throw d.error("tunnel", "a tunnel domain needs a [domain.tunnel] table");
    TunnelSettings ts;
    const std::string shape = t->choice("shape", "circle", {"circle", "horseshoe", "rectangle"});
    ts.shape = shape == "circle" ? TunnelShape::Circle
        : shape == "horseshoe"   ? TunnelShape::Horseshoe
                                 : TunnelShape::Rectangle;
    ts.center = t->vec3("center", centre);
    ts.trend = t->number("trend", 0.0, kAzimuth);
    ts.plunge = t->number("plunge", 0.0, Range::closed(-90.0, 90.0));
    if (ts.shape != TunnelShape::Rectangle) {
      ts.radius = t->number("radius", Range::positive());
      ts.sides = int(t->integer("sides", 16, 3, 1024));
    }
    if (ts.shape == TunnelShape::Rectangle) ts.width = t->number("width", Range::positive());
    if (ts.shape != TunnelShape::Circle) ts.height = t->number("height", Range::positive());
    t->finish();
    out.tunnel = ts;
  }
}

void read_joint_set(CaseTable& j, JointSetSettings& js) {
  js.dip = j.number("dip", kDip);
  js.dip_direction = j.number("dip_direction", kAzimuth);
  js.spacing = j.number("spacing", Range::positive());
  const std::string dist = j.choice("spacing_distribution", "constant", {"constant", "exponential", "lognormal"});
  js.spacing_distribution = dist == "constant" ? SpacingDistribution::Constant
      : dist == "exponential"                  ? SpacingDistribution::Exponential
                                               : SpacingDistribution::Lognormal;
  js.spacing_sd = j.number("spacing_sd", 0.0, Range::non_negative());
  js.origin = j.vec3("origin", Vec3::Zero());
  js.persistence = j.number("persistence", 1.0, Range{0.0, 1.0, true, false});
  js.patch_size = j.number("patch_size", 0.0, Range::non_negative());
  js.fisher_k = j.number("fisher_k", 0.0, Range::non_negative());
  js.aperture = j.number("aperture", 1e-4, Range::positive());
  if (j.has("normal_stiffness")) js.strength.normal_stiffness = j.number("normal_stiffness", Range::positive());
  if (j.has("shear_stiffness")) js.strength.shear_stiffness = j.number("shear_stiffness", Range::positive());
  if (j.has("friction_angle")) js.strength.friction_angle = j.number("friction_angle", Range::half_open(0.0, 90.0));
  if (j.has("cohesion")) js.strength.cohesion = j.number("cohesion", Range::non_negative());
  if (j.has("tensile_strength")) js.strength.tensile_strength = j.number("tensile_strength", Range::non_negative());
}

/// Fractures from a CSV file; '#' lines and blank lines are skipped. Discs: a header naming the columns
/// cx, cy, cz, radius, dip, dip_direction and optionally aperture (any order), one disc per line.
/// Polygons: a header naming polygon, x, y, z and optionally aperture; consecutive lines with the same
/// polygon label are the vertices of one convex polygon, in order.
void read_fracture_csv(CaseTable& t, const std::string& csv, double default_aperture,
                       std::vector<FractureSettings>& out) {
  std::filesystem::path p(csv);
  if (p.is_relative()) p = std::filesystem::path(t.file()).parent_path() / p;
  std::ifstream in(p);
  if (!in) throw t.error("csv", "cannot open fracture file '" + p.string() + "'");
  const std::string name = p.string();
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  const std::vector<std::string> disc_cols = {"cx", "cy", "cz", "radius", "dip", "dip_direction"};
  const std::vector<std::string> polygon_cols = {"polygon", "x", "y", "z"};
  std::vector<std::string> required;
  std::map<std::string, std::size_t> col;
  std::string current_label;
  bool polygons = false;
  const std::size_t first = out.size();
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t\r")] == '#') continue;
    const std::vector<std::string> cells = split_csv_cells(line);
    if (col.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i) col[cells[i]] = i;
      polygons = col.count("polygon") != 0;
      required = polygons ? polygon_cols : disc_cols;
      for (const std::string& r : required)
        if (!col.count(r))
          throw InputError(name, line_no, r,
                           "the CSV header must name the columns cx, cy, cz, radius, dip, dip_direction [, aperture] "
                           "(discs) or polygon, x, y, z [, aperture] (polygons)");
      for (const auto& [k, i] : col) {
        (void)i;
        if (k != "aperture" && std::find(required.begin(), required.end(), k) == required.end())
          throw InputError(name, line_no, k, "unknown CSV column");
      }
      continue;
    }
    auto value = [&](const std::string& key, Range r) {
      const std::size_t i = col.at(key);
      if (i >= cells.size()) throw InputError(name, line_no, key, "missing value");
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(cells[i], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cells[i].size())
        throw InputError(name, line_no, key, "expected a number, got '" + cells[i] + "'");
      if (!r.contains(x)) throw InputError(name, line_no, key, "expected " + r.describe() + ", got " + cells[i]);
      return x;
    };
    // An optional column may be left empty on a line: the default applies.
    auto has_cell = [&](const std::string& key) {
      auto it = col.find(key);
      return it != col.end() && it->second < cells.size() && !cells[it->second].empty();
    };
    if (polygons) {
      const std::size_t i = col.at("polygon");
      const std::string label = i < cells.size() ? cells[i] : "";
      if (label.empty()) throw InputError(name, line_no, "polygon", "missing polygon label");
      if (out.size() == first || label != current_label) {
        FractureSettings f;
        f.aperture = has_cell("aperture") ? value("aperture", Range::positive()) : default_aperture;
        out.push_back(f);
        current_label = label;
      }
      out.back().polygon.emplace_back(value("x", Range::any()), value("y", Range::any()), value("z", Range::any()));
      continue;
    }
    FractureSettings f;
    f.center = Vec3(value("cx", Range::any()), value("cy", Range::any()), value("cz", Range::any()));
    f.radius = value("radius", Range::positive());
    f.dip = value("dip", kDip);
    f.dip_direction = value("dip_direction", kAzimuth);
    f.aperture = has_cell("aperture") ? value("aperture", Range::positive()) : default_aperture;
    out.push_back(f);
  }
  if (col.empty()) throw t.error("csv", "fracture file '" + name + "' has no header line");
  for (std::size_t k = first; k < out.size(); ++k)
    if (polygons && out[k].polygon.size() < 3)
      throw t.error("csv", "a polygon in '" + name + "' has fewer than 3 vertices");
}

void read_fracture(CaseTable& t, std::vector<FractureSettings>& out) {
  const double aperture = t.number("aperture", 1e-4, Range::positive());
  if (t.has("csv")) {
    read_fracture_csv(t, t.string("csv"), aperture, out);
    return;
  }
  FractureSettings f;
  f.aperture = aperture;
  if (t.has("polygon")) {
    f.polygon = t.vec3s("polygon", 3);
  } else {
    f.center = t.vec3("center");
    f.radius = t.number("radius", Range::positive());
    f.dip = t.number("dip", kDip);
    f.dip_direction = t.number("dip_direction", kAzimuth);
  }
  out.push_back(f);
}

void read_dfn(CaseTable& t, DfnSettings& d) {
  d.p32 = t.number("p32", Range::non_negative());
  const std::string dist = t.choice("radius_distribution", "power_law", {"power_law", "lognormal"});
  d.radius_distribution = dist == "power_law" ? RadiusDistribution::PowerLaw : RadiusDistribution::Lognormal;
  if (d.radius_distribution == RadiusDistribution::PowerLaw) {
    d.radius_min = t.number("radius_min", d.radius_min, Range::positive());
    d.radius_max = t.number("radius_max", d.radius_max, Range::positive());
    if (!(d.radius_max > d.radius_min)) throw t.error("radius_max", "expected radius_max > radius_min");
    d.exponent = t.number("exponent", d.exponent, Range{1.0, std::numeric_limits<double>::infinity(), true, false});
  } else {
    d.radius_mean = t.number("radius_mean", d.radius_mean, Range::positive());
    d.radius_sd = t.number("radius_sd", d.radius_sd, Range::positive());
  }
  d.dip = t.number("dip", 0.0, kDip);
  d.dip_direction = t.number("dip_direction", 0.0, kAzimuth);
  d.fisher_k = t.number("fisher_k", 0.0, Range::non_negative());
  d.aperture = t.number("aperture", 1e-4, Range::positive());
  if (t.has("region_min") || t.has("region_max")) {
    d.region_min = t.vec3("region_min");
    d.region_max = t.vec3("region_max");
    for (int k = 0; k < 3; ++k)
      if (!(d.region_max[k] > d.region_min[k]))
        throw t.error("region_max", "expected region_max > region_min in x, y and z");
  }
}

}  // namespace

void read_model_sections(CaseTable& root, std::vector<CaseTable>& joint_sets, Case& c) {
  ModelSettings& m = c.model;
  if (std::optional<CaseTable> d = root.table("domain")) {
    read_domain(*d, m.domain);
    d->finish();
  }
  m.joint_sets.clear();
  for (CaseTable& j : joint_sets) {
    JointSetSettings js;
    read_joint_set(j, js);
    m.joint_sets.push_back(js);
  }
  m.fractures.clear();
  for (CaseTable& t : root.tables("fracture")) {
    read_fracture(t, m.fractures);
    t.finish();
  }
  m.dfn.clear();
  if (root.has("dfn")) {
    if (root.value().as_table().at("dfn").is_array()) {
      for (CaseTable& t : root.tables("dfn")) {
        m.dfn.emplace_back();
        read_dfn(t, m.dfn.back());
        t.finish();
      }
    } else {
      std::optional<CaseTable> t = root.table("dfn");
      m.dfn.emplace_back();
      read_dfn(*t, m.dfn.back());
      t->finish();
    }
  }
  if (std::optional<CaseTable> t = root.table("cut")) {
    m.cut.tolerance = t->number("tolerance", m.cut.tolerance, Range::open(0.0, 1e-3));
    m.cut.min_volume = t->number("min_volume", m.cut.min_volume, Range::half_open(0.0, 1.0));
    m.cut.max_aspect =
        t->number("max_aspect", m.cut.max_aspect, Range{1.0, std::numeric_limits<double>::infinity(), true, false});
    const std::string a = t->choice("sliver_action", "uncut", {"uncut", "report"});
    m.cut.sliver_action = a == "uncut" ? SliverAction::Uncut : SliverAction::Report;
    m.cut.max_blocks = t->number("max_blocks", m.cut.max_blocks, Range::closed(1.0, 1e9));
    t->finish();
  }
}

}  // namespace talus::io
