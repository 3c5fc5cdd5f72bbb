#include "flow/block_faces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "blocks/polygon.hpp"

namespace talus::flow {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Box2 {
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  void add(double x, double y) {
    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  }
  bool overlaps(const Box2& o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
};

/// In-plane coordinates of a fracture (the frame of blocks::Fracture's patches).
struct Frame {
  Vec3 n, u, v;
  explicit Frame(const Vec3& normal) : n(normal), u(normal.unitOrthogonal()), v(normal.cross(u)) {}
  Box2 box(const std::vector<Vec3>& poly, double grow) const {
    Box2 b;
    for (const Vec3& p : poly) b.add(u.dot(p), v.dot(p));
    b.x0 -= grow, b.y0 -= grow, b.x1 += grow, b.y1 += grow;
    return b;
  }
};

/// A uniform grid over 2D boxes: query(box, f) calls f(id) once for every box that overlaps `box`.
class Grid2 {
 public:
  explicit Grid2(std::vector<Box2> boxes) : boxes_(std::move(boxes)), stamp_(boxes_.size(), 0) {
    if (boxes_.empty()) return;
    Box2 all;
    for (const Box2& b : boxes_) all.add(b.x0, b.y0), all.add(b.x1, b.y1);
    x0_ = all.x0, y0_ = all.y0;
    n_ = std::clamp(int(std::ceil(std::sqrt(double(boxes_.size())))), 1, 256);
    w_ = std::max((all.x1 - all.x0) / n_, 1e-300);
    h_ = std::max((all.y1 - all.y0) / n_, 1e-300);
    cells_.resize(std::size_t(n_) * n_);
    for (std::size_t i = 0; i < boxes_.size(); ++i)
      visit(boxes_[i], [&](std::vector<int>& cell) { cell.push_back(int(i)); });
  }
  template <class F>
  void query(const Box2& b, F&& f) {
    if (boxes_.empty()) return;
    ++tick_;
    visit(b, [&](const std::vector<int>& cell) {
      for (int id : cell)
        if (stamp_[id] != tick_ && boxes_[id].overlaps(b)) stamp_[id] = tick_, f(id);
    });
  }

 private:
  template <class F>
  void visit(const Box2& b, F&& f) {
    const auto cell = [&](double x, double origin, double size) {
      return std::clamp(int(std::floor((x - origin) / size)), 0, n_ - 1);
    };
    const int i0 = cell(b.x0, x0_, w_), i1 = cell(b.x1, x0_, w_), j0 = cell(b.y0, y0_, h_), j1 = cell(b.y1, y0_, h_);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) f(cells_[std::size_t(j) * n_ + i]);
  }
  std::vector<Box2> boxes_;
  std::vector<std::uint64_t> stamp_;
  std::uint64_t tick_ = 0;
  std::vector<std::vector<int>> cells_;
  double x0_ = 0, y0_ = 0, w_ = 1, h_ = 1;
  int n_ = 1;
};

/// A face of a block on a fracture, as a polygon counter-clockwise about the fracture normal.
struct SideFace {
  BodyId block;
  int face;
  std::vector<Vec3> polygon;
  double area;
};

std::vector<Vec3> oriented(std::vector<Vec3> poly, const Vec3& n) {
  if (blocks::polygon_normal(poly).dot(n) < 0) std::reverse(poly.begin(), poly.end());
  return poly;
}

/// Length of the segment p-q inside the convex polygon `clip` (counter-clockwise about n) [m].
double segment_inside(const Vec3& p, const Vec3& q, const std::vector<Vec3>& clip, const Vec3& n) {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = q - p;
  for (std::size_t k = 0; k < clip.size() && t0 < t1; ++k) {
    const Vec3& a = clip[k];
    const Vec3 m = (clip[(k + 1) % clip.size()] - a).cross(n);  // outward in-plane normal of the edge
    const double num = m.dot(a - p), den = m.dot(d);            // inside: t den <= num
    if (den == 0.0) {
      if (num < 0.0) return 0.0;
    } else if (den > 0.0) {
      t1 = std::min(t1, num / den);
    } else {
      t0 = std::max(t0, num / den);
    }
  }
  return t1 > t0 ? (t1 - t0) * d.norm() : 0.0;
}

/// The pairs of fracture f: every overlap of a lower face with an upper face.
void pair_faces(FractureId f, const Vec3& n, const std::vector<SideFace>& lower, const std::vector<SideFace>& upper,
                double tol, std::vector<FacePair>& out) {
  const Frame frame(n);
  std::vector<Box2> boxes;
  for (const SideFace& s : upper) boxes.push_back(frame.box(s.polygon, tol));
  Grid2 grid(std::move(boxes));
  for (const SideFace& lo : lower)
    grid.query(frame.box(lo.polygon, tol), [&](int k) {
      const SideFace& up = upper[std::size_t(k)];
      std::vector<Vec3> overlap = clip_convex(lo.polygon, up.polygon, n);
      if (overlap.size() < 3) return;
      const double area = blocks::polygon_area(overlap);
      if (!(area > 1e-9 * std::min(lo.area, up.area))) return;
      FacePair p;
      p.fracture = f;
      p.lower = lo.block, p.upper = up.block;
      p.lower_face = lo.face, p.upper_face = up.face;
      p.area = area;
      p.centroid = blocks::polygon_centroid(overlap);
      p.normal = n;
      p.polygon = std::move(overlap);
      out.push_back(std::move(p));
    });
}

}  // namespace

std::vector<Vec3> clip_convex(const std::vector<Vec3>& poly, const std::vector<Vec3>& clip, const Vec3& normal) {
  std::vector<Vec3> out = poly;
  for (std::size_t k = 0; k < clip.size() && out.size() >= 3; ++k) {
    const Vec3& a = clip[k];
    const Vec3 m = (clip[(k + 1) % clip.size()] - a).cross(normal);
    const double len = m.norm();
    if (!(len > 0)) continue;
    blocks::Plane half{m / len, m.dot(a) / len};
    out = blocks::clip_polygon(out, half);
  }
  return out;
}

FaceMap build_face_map(const blocks::Model& model, const Network& net, const Discretisation& d) {
  FaceMap map;
  const std::size_t nf = model.fractures.size();
  std::vector<std::vector<SideFace>> lower(nf), upper(nf);
  for (std::size_t i = 0; i < model.blocks.size(); ++i) {
    const blocks::Polyhedron& b = model.blocks[i];
    for (std::size_t j = 0; j < b.faces().size(); ++j) {
      const blocks::Face& face = b.faces()[j];
      if (face.fracture < 0 || std::size_t(face.fracture) >= nf) continue;
      const Vec3& n = model.fractures[std::size_t(face.fracture)].plane.normal;
      std::vector<Vec3> poly;
      for (int v : face.loop) poly.push_back(b.vertices()[std::size_t(v)]);
      poly = oriented(std::move(poly), n);
      SideFace s{BodyId(i), int(j), poly, blocks::polygon_area(poly)};
      (face.plane.normal.dot(n) > 0 ? lower : upper)[std::size_t(face.fracture)].push_back(std::move(s));
    }
  }
  const double tol = std::max(model.tolerance, net.tolerance);
  for (std::size_t f = 0; f < nf; ++f)
    if (!lower[f].empty() && !upper[f].empty())
      pair_faces(FractureId(f), model.fractures[f].plane.normal, lower[f], upper[f], tol, map.pairs);

  // Per source fracture: its pairs in a grid, and the network pieces on it (the open part).
  std::vector<std::vector<int>> pairs_of(nf), pieces_of(nf);
  for (std::size_t p = 0; p < map.pairs.size(); ++p) pairs_of[std::size_t(map.pairs[p].fracture)].push_back(int(p));
  for (std::size_t k = 0; k < net.fractures.size(); ++k)
    if (net.fractures[k].source >= 0 && std::size_t(net.fractures[k].source) < nf)
      pieces_of[std::size_t(net.fractures[k].source)].push_back(int(k));
  std::vector<std::optional<Grid2>> grids(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    if (pairs_of[f].empty()) continue;
    const Frame frame(model.fractures[f].plane.normal);
    std::vector<Box2> boxes;
    for (int p : pairs_of[f]) boxes.push_back(frame.box(map.pairs[std::size_t(p)].polygon, tol));
    grids[f].emplace(std::move(boxes));
    for (int k : pieces_of[f]) {
      const std::vector<Vec3> piece = oriented(net.fractures[std::size_t(k)].polygon, frame.n);
      grids[f]->query(frame.box(piece, tol), [&](int i) {
        FacePair& pair = map.pairs[std::size_t(pairs_of[f][std::size_t(i)])];
        pair.open_area += blocks::polygon_area(clip_convex(pair.polygon, piece, frame.n));
      });
    }
  }

  // Elements onto pairs.
  const std::size_t m = d.elements();
  const int npe = d.nodes_per_element;
  map.begin.assign(m + 1, 0);
  map.extent.assign(m, 0.0);
  std::vector<FractureId> unmatched;
  for (std::size_t e = 0; e < m; ++e) {
    map.begin[e] = std::int32_t(map.pair.size());
    const FractureId f = net.fractures[std::size_t(d.element_fracture[e])].source;
    std::vector<Vec3> shape;
    for (int k = 0; k < npe; ++k) shape.push_back(d.node(std::size_t(d.element_nodes[e * npe + k])));
    const bool pipe = npe == 2;
    map.extent[e] = pipe ? (shape[1] - shape[0]).norm() : blocks::polygon_area(shape);
    double covered = 0.0;
    if (f >= 0 && std::size_t(f) < nf && grids[std::size_t(f)]) {
      const Frame frame(model.fractures[std::size_t(f)].plane.normal);
      if (!pipe) shape = oriented(std::move(shape), frame.n);
      grids[std::size_t(f)]->query(frame.box(shape, tol), [&](int i) {
        const int p = pairs_of[std::size_t(f)][std::size_t(i)];
        const std::vector<Vec3>& poly = map.pairs[std::size_t(p)].polygon;
        const double w = pipe ? segment_inside(shape[0], shape[1], poly, frame.n)
                              : blocks::polygon_area(clip_convex(shape, poly, frame.n));
        if (!(w > 1e-12 * map.extent[e])) return;
        map.pair.push_back(p);
        map.weight.push_back(w);
        covered += w;
      });
    }
    const double off = std::max(0.0, map.extent[e] - covered);
    if (off > 1e-6 * map.extent[e]) {
      ++map.unmatched;
      map.unmatched_extent += off;
      unmatched.push_back(f);
    }
  }
  map.begin[m] = std::int32_t(map.pair.size());
  std::sort(unmatched.begin(), unmatched.end());
  unmatched.erase(std::unique(unmatched.begin(), unmatched.end()), unmatched.end());
  map.unmatched_fractures = std::move(unmatched);

  return map;
}

}  // namespace talus::flow
