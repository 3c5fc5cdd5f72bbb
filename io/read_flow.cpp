// Reader for [flow], [flow.network], [flow.aperture] and [[flow.boundary]] (docs/cases/flow.md).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/csv.hpp"
#include "io/read_sections.hpp"

namespace talus::io {

namespace {

/// Per-fracture apertures: a header naming the columns `fracture` and `aperture` (any order, other
/// columns ignored), then one row per fracture; '#' lines and blank lines are skipped.
void read_aperture_csv(CaseTable& t, flow::ApertureSettings& a) {
  std::filesystem::path p(a.file);
  if (p.is_relative()) p = std::filesystem::path(t.file()).parent_path() / p;
  std::ifstream in(p);
  if (!in) throw t.error("file", "cannot open aperture file '" + p.string() + "'");
  const std::string name = p.string();
  a.file = name;
  std::string line;
  int line_no = 0, col_f = -1, col_b = -1;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> cells = split_csv_cells(line);
    if (col_f < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == "fracture") col_f = int(i);
        if (cells[i] == "aperture") col_b = int(i);
      }
      if (col_f < 0 || col_b < 0)
        throw InputError(name, line_no, "", "expected a header naming the columns fracture, aperture");
      columns = cells.size();
      continue;
    }
    if (cells.size() != columns)
      throw InputError(
          name, line_no, "",
          "expected " + std::to_string(columns) + " cells as in the header, got " + std::to_string(cells.size()));
    flow::ApertureSettings::Row r;
    r.line = line_no;
    try {
      std::size_t used = 0;
      const long id = std::stol(cells[col_f], &used);
      if (used != cells[col_f].size() || id < 0) throw std::invalid_argument("id");
      r.fracture = FractureId(id);
    } catch (const std::exception&) {
      throw InputError(name, line_no, "fracture", "expected a fracture id (0, 1, ...), got \"" + cells[col_f] + "\"");
    }
    try {
      std::size_t used = 0;
      r.aperture = std::stod(cells[col_b], &used);
      if (used != cells[col_b].size()) throw std::invalid_argument("aperture");
    } catch (const std::exception&) {
      throw InputError(name, line_no, "aperture", "expected a number, got \"" + cells[col_b] + "\"");
    }
    if (!(r.aperture > 0) || !std::isfinite(r.aperture))
      throw InputError(name, line_no, "aperture", "expected an aperture > 0 [m], got " + cells[col_b]);
    a.rows.push_back(r);
  }
  if (col_f < 0)
    throw InputError(name, line_no, "", "the aperture file is empty (expected a header fracture, aperture)");
}

void read_aperture(CaseTable& t, flow::ApertureSettings& a) {
  a.model = t.choice("model", "fracture", {"fracture", "constant", "csv", "lognormal", "size"});
  if (a.model == "constant") a.value = t.number("value", Range::positive());
  if (a.model == "lognormal") {
    a.mean = t.number("mean", Range::positive());
    a.sd = t.number("sd", Range::positive());
  }
  if (a.model == "size") {
    a.coefficient = t.number("coefficient", Range::positive());
    a.exponent = t.number("exponent", 0.5, Range::closed(-3.0, 3.0));
  }
  if (a.model == "csv") {
    a.file = t.string("file");
    read_aperture_csv(t, a);
  }
  a.hydraulic = t.choice("hydraulic", "mechanical", {"mechanical", "factor", "barton"});
  if (a.hydraulic == "factor") a.factor = t.number("factor", Range{0.0, 1.0, true, false});
  if (a.hydraulic == "barton") a.jrc = t.number("jrc", Range::closed(0.5, 20.0));
  t.finish();
}

void read_boundary(std::vector<CaseTable>& tables, flow::FlowSettings& f) {
  for (CaseTable& b : tables) {
    flow::FaceCondition c;
    const std::string face = b.choice("face", "", {"x-", "x+", "y-", "y+", "z-", "z+"});
    if (face.empty()) throw b.error("face", "expected the face: \"x-\", \"x+\", \"y-\", \"y+\", \"z-\" or \"z+\"");
    for (int k = 0; k < 6; ++k)
      if (face == flow::kBoxFaceNames[k]) c.face = flow::BoxFace(k);
    for (const flow::FaceCondition& o : f.boundary)
      if (o.face == c.face) throw b.error("face", "face \"" + face + "\" has a condition already");
    if (b.has("head") == b.has("pressure")) throw b.error("head", "expected exactly one of head [m] or pressure [Pa]");
    if (b.has("head")) c.head = b.number("head", Range::any());
    else c.pressure = b.number("pressure", Range::any());
    b.finish();
    f.boundary.push_back(c);
  }
}

}  // namespace

void read_flow_sections(CaseTable& root, Case& c) {
  std::optional<CaseTable> t = root.table("flow");
  if (!t) return;
  flow::FlowSettings& f = c.flow;
  f.present = true;
  f.discretisation = t->choice("discretisation", "mesh", {"mesh", "graph"});
  f.graph_edges = t->choice("graph_edges", "delaunay", {"delaunay", "complete"});
  if (t->has("element_size")) f.element_size = t->number("element_size", Range::positive());
  f.solver = t->choice("solver", "auto", {"auto", "cg", "cholmod"});
  f.tolerance = t->number("tolerance", 1e-12, Range{0.0, 1e-3, true, false});
  f.max_iterations = int(t->integer("max_iterations", 0, 0, 1'000'000'000));
  f.viscosity = t->number("viscosity", 1e-3, Range::positive());
  f.density = t->number("density", 1000.0, Range::positive());
  f.gravity = t->number("gravity", 9.81, Range::positive());
  f.tensor = t->boolean("tensor", false);
  if (auto n = t->table("network")) {
    f.network.tolerance = n->number("tolerance", 1e-9, Range::open(0.0, 1e-2));
    f.network.disc_sides = int(n->integer("disc_sides", 16, 3, 720));
    f.network.remove_isolated = n->boolean("remove_isolated", true);
    f.network.remove_dead_ends = n->boolean("remove_dead_ends", false);
    n->finish();
  }
  if (auto a = t->table("aperture")) read_aperture(*a, f.aperture);
  if (auto st = t->table("study")) {
    f.study.present = true;
    f.study.p32 = st->numbers("p32", 1, Range::positive());
    f.study.seeds = int(st->integer("seeds", 5, 1, 1000));
    if (c.model.dfn.size() != 1)
      throw st->error("p32", "a flow study redraws one [dfn]; the case has " + std::to_string(c.model.dfn.size()));
    st->finish();
  }
  std::vector<CaseTable> bc = t->tables("boundary");
  read_boundary(bc, f);
  if (f.boundary.size() == 1)
    throw bc[0].error("face", "flow needs conditions on at least two faces (one [[flow.boundary]] given)");
  if (f.boundary.empty() && !f.tensor && !f.study.present)
    throw t->error("boundary",
                   "no pressure faces: give [[flow.boundary]] tables (face, head or pressure) on at least two faces, "
                   "or tensor = true");
  if (c.model.domain.type != "box")
    throw t->error("discretisation",
                   "flow needs a [domain] of type \"box\" (the case has \"" + c.model.domain.type + "\")");
  t->finish();
}

}  // namespace talus::io
