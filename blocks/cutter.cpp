// The cutter (docs/blocks.md): intact domain -> joint sets -> explicit fractures and DFN -> excavation
// -> face fractions, sliver report and statistics.
#include "blocks/cutter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "blocks/polygon.hpp"
#include "core/error.hpp"
#include "core/orientation.hpp"

namespace talus::blocks {

namespace {

void check(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw InputError("", 0, key, what);
}

struct Piece {
  Polyhedron poly;
  double lo = 0.0, hi = 0.0;  // extent along the sweep direction [m]
};

/// Cuts blocks by fractures and planes, applying the sliver rule to every cut.
class Cutter {
 public:
  Cutter(double tol, double min_volume, double max_aspect, SliverAction action, CutStatistics& stats)
      : tol_(tol), min_volume_(min_volume), max_aspect_(max_aspect), action_(action), stats_(stats) {}

  double tolerance() const { return tol_; }
  bool merges() const { return action_ == SliverAction::Uncut; }
  void count_merge() { ++stats_.slivers_merged; }

  bool is_sliver(const Polyhedron& p) const {
    if (p.volume() < min_volume_) return true;
    return std::isfinite(max_aspect_) && p.aspect_ratio() > max_aspect_;
  }

  /// Splits `b` by `plane`; the cut faces get `origin`, `fracture` and `fraction`. With `finite`
  /// (disc, polygon) the cut is kept only if the fracture covers part of the cut face. Returns false
  /// (and leaves `r` meaningless) if the block is not cut.
  bool cut(const Polyhedron& b, const Plane& plane, FaceOrigin origin, const Fracture* fracture, bool allow_uncut,
           SplitResult& r) {
    r = split(b, plane, tol_);
    if (!r.was_cut()) return false;
    double fraction = origin == FaceOrigin::Construction ? 0.0 : 1.0;
    if (fracture && (fracture->shape == FractureShape::Disc || fracture->shape == FractureShape::Polygon)) {
      fraction = fracture_fraction(*fracture, r.below.face_polygon(r.below_cap));
      if (!(fraction > 0)) return false;
    }
    if (allow_uncut && action_ == SliverAction::Uncut && (is_sliver(r.below) || is_sliver(r.above))) {
      ++stats_.slivers_merged;
      return false;
    }
    for (auto [poly, cap] : {std::pair{&r.below, r.below_cap}, std::pair{&r.above, r.above_cap}}) {
      Face& f = poly->faces()[cap];
      f.origin = origin;
      f.fracture = fracture ? fracture->id : -1;
      f.fracture_fraction = fraction;
    }
    ++stats_.cuts;
    return true;
  }

 private:
  double tol_, min_volume_, max_aspect_;
  SliverAction action_;
  CutStatistics& stats_;
};

Aabb fracture_bounds(const Fracture& f, double tol) {
  Aabb b;
  const double inf = std::numeric_limits<double>::infinity();
  if (f.shape == FractureShape::Disc) {
    const Vec3 n = f.plane.normal;
    const Vec3 half(f.radius * std::sqrt(std::max(0.0, 1 - n.x() * n.x())),
                    f.radius * std::sqrt(std::max(0.0, 1 - n.y() * n.y())),
                    f.radius * std::sqrt(std::max(0.0, 1 - n.z() * n.z())));
    b.extend(f.center - half - Vec3::Constant(tol));
    b.extend(f.center + half + Vec3::Constant(tol));
  } else if (f.shape == FractureShape::Polygon) {
    for (const Vec3& p : f.polygon) {
      b.extend(p - Vec3::Constant(tol));
      b.extend(p + Vec3::Constant(tol));
    }
  } else {
    b.extend(Vec3::Constant(-inf));
    b.extend(Vec3::Constant(inf));
  }
  return b;
}

/// Cuts every block by the planes of one joint set with a sweep along the set's mean normal `m`:
/// each block meets only the planes whose extent along m overlaps its own, found by binary search.
void cut_joint_set(std::vector<Polyhedron>& blocks, const std::vector<Fracture>& fractures, const std::vector<int>& set,
                   const Vec3& m, const Vec3& centre, double radius, Cutter& cutter) {
  if (set.empty()) return;
  const double tol = cutter.tolerance();
  struct Span {
    double a, b;
    int fracture;
  };
  std::vector<Span> spans;
  double width = 0.0;
  for (int i : set) {
    const Plane& p = fractures[i].plane;
    // Points of plane p within the sphere (centre, radius) that bounds the domain: m.x spans
    // m.x0 +- radius |m - (m.n) n|, x0 the projection of the centre on the plane.
    const Vec3 x0 = centre - p.signed_distance(centre) * p.normal;
    const double half = radius * (m - m.dot(p.normal) * p.normal).norm();
    spans.push_back({m.dot(x0) - half, m.dot(x0) + half, i});
    width = std::max(width, 2 * half);
  }
  std::sort(spans.begin(), spans.end(), [](const Span& x, const Span& y) { return x.a < y.a; });
  std::vector<Polyhedron> out;
  out.reserve(blocks.size() * 2);
  std::vector<Piece> active;
  SplitResult r;
  auto extent = [&](Piece& p) {
    p.lo = 1e300;
    p.hi = -1e300;
    for (const Vec3& v : p.poly.vertices()) {
      const double s = m.dot(v);
      p.lo = std::min(p.lo, s);
      p.hi = std::max(p.hi, s);
    }
  };
  for (Polyhedron& block : blocks) {
    active.clear();
    active.push_back({std::move(block), 0, 0});
    extent(active[0]);
    auto first = std::lower_bound(spans.begin(), spans.end(), active[0].lo - width - tol,
                                  [](const Span& s, double x) { return s.a < x; });
    const double top = active[0].hi + tol;
    for (auto it = first; it != spans.end() && it->a <= top; ++it) {
      // Pieces entirely below this span cannot meet it or any later one (spans sorted by a).
      for (std::size_t k = 0; k < active.size();) {
        if (active[k].hi + tol < it->a) {
          out.push_back(std::move(active[k].poly));
          active[k] = std::move(active.back());
          active.pop_back();
        } else {
          ++k;
        }
      }
      const Fracture& f = fractures[it->fracture];
      const std::size_t n_active = active.size();
      for (std::size_t k = 0; k < n_active; ++k) {
        if (active[k].hi + tol < it->a || active[k].lo - tol > it->b) continue;
        if (!cutter.cut(active[k].poly, f.plane, FaceOrigin::Fracture, &f, true, r)) continue;
        active[k].poly = std::move(r.below);
        extent(active[k]);
        Piece up{std::move(r.above), 0, 0};
        extent(up);
        active.push_back(std::move(up));
      }
    }
    for (Piece& p : active) out.push_back(std::move(p.poly));
  }
  blocks = std::move(out);
}

/// Uniform grid over the bounding boxes of the fractures that are not joint-set planes (they do not
/// change while cutting); unbounded ones (explicit persistent planes) are kept in a global list.
class FractureIndex {
 public:
  FractureIndex(const std::vector<Fracture>& fractures, const Aabb& domain, double tol) {
    lo_ = domain.min;
    const Vec3 size = domain.size();
    h_ = std::max(size.maxCoeff() / 32.0, tol);
    for (int k = 0; k < 3; ++k) n_[k] = std::max(1, int(std::ceil(size[k] / h_)));
    cells_.resize(std::size_t(n_[0]) * n_[1] * n_[2]);
    for (const Fracture& f : fractures) {
      if (f.joint_set >= 0) continue;
      const Aabb b = fracture_bounds(f, tol);
      if (!b.min.allFinite() || !b.max.allFinite()) {
        global_.push_back(f.id);
        continue;
      }
      if (!b.overlaps(domain)) continue;
      for_cells(b, [&](std::size_t c) { cells_[c].push_back(f.id); });
    }
  }
  /// Ids of the fractures whose bounding box may overlap `b`, ascending (= cutting order).
  void query(const Aabb& b, std::vector<int>& out) const {
    out = global_;
    for_cells(b, [&](std::size_t c) { out.insert(out.end(), cells_[c].begin(), cells_[c].end()); });
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

 private:
  template <class F>
  void for_cells(const Aabb& b, F&& f) const {
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::clamp(int(std::floor((b.min[k] - lo_[k]) / h_)), 0, n_[k] - 1);
      hi[k] = std::clamp(int(std::floor((b.max[k] - lo_[k]) / h_)), 0, n_[k] - 1);
    }
    for (int i = lo[0]; i <= hi[0]; ++i)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int k = lo[2]; k <= hi[2]; ++k) f((std::size_t(i) * n_[1] + j) * n_[2] + k);
  }
  Vec3 lo_;
  double h_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<std::vector<int>> cells_;
  std::vector<int> global_;
};

/// Cuts every block by the explicit and DFN fractures that meet it, in fracture order. Block by block:
/// a block's cuts do not depend on other blocks, so this equals cutting fracture by fracture.
void cut_fractures(std::vector<Polyhedron>& blocks, const std::vector<Fracture>& fractures, const Aabb& domain,
                   Cutter& cutter) {
  const FractureIndex index(fractures, domain, cutter.tolerance());
  std::vector<Polyhedron> out;
  out.reserve(blocks.size());
  std::vector<int> candidates;
  std::vector<Polyhedron> pieces;
  std::vector<Aabb> bounds;
  SplitResult r;
  for (Polyhedron& block : blocks) {
    index.query(block.bounds(), candidates);
    pieces.clear();
    bounds.clear();
    bounds.push_back(block.bounds());
    pieces.push_back(std::move(block));
    for (int id : candidates) {
      const Fracture& f = fractures[id];
      const Aabb fb = fracture_bounds(f, cutter.tolerance());
      const std::size_t n = pieces.size();
      for (std::size_t i = 0; i < n; ++i) {
        if (!bounds[i].overlaps(fb)) continue;
        if (!cutter.cut(pieces[i], f.plane, FaceOrigin::Fracture, &f, true, r)) continue;
        pieces[i] = std::move(r.below);
        bounds[i] = pieces[i].bounds();
        bounds.push_back(r.above.bounds());
        pieces.push_back(std::move(r.above));
      }
    }
    for (Polyhedron& p : pieces) out.push_back(std::move(p));
  }
  blocks = std::move(out);
}

bool same_plane(const Plane& a, const Plane& b, double tol) {
  return a.normal.dot(b.normal) > 1.0 - 1e-9 && std::abs(a.offset - b.offset) <= tol;
}

/// Merges each sliver in `pieces` into a neighbour sharing a face with it when their union is convex:
/// the convex hull of both vertex sets has the volume of the two (within tol x hull area). The merged
/// block takes, for each of its faces, the attributes of the coplanar original face of largest area.
/// Slivers with no such neighbour stay (and are reported by cut()).
void merge_slivers(std::vector<Polyhedron>& pieces, Cutter& cutter) {
  const double tol = cutter.tolerance();
  std::vector<char> dead(pieces.size(), 0);
  std::vector<Aabb> box;
  for (const Polyhedron& p : pieces) box.push_back(p.bounds());
  auto grow = [&](Aabb b) {
    b.min -= Vec3::Constant(tol);
    b.max += Vec3::Constant(tol);
    return b;
  };
  for (std::size_t s = 0; s < pieces.size(); ++s) {
    if (dead[s] || !cutter.is_sliver(pieces[s])) continue;
    // First try neighbours across a Construction face (no fracture is lost), then across any face
    // (the fracture there is dropped for this pair, as an uncut would).
    bool merged = false;
    for (int pass = 0; pass < 2 && !merged; ++pass)
      for (std::size_t t = 0; t < pieces.size(); ++t) {
        if (t == s || dead[t] || !grow(box[s]).overlaps(box[t])) continue;
        // Shared face: opposite coplanar faces.
        bool shares = false;
        for (const Face& a : pieces[s].faces())
          for (const Face& b : pieces[t].faces())
            shares = shares ||
                ((pass == 1 || (a.origin == FaceOrigin::Construction && b.origin == FaceOrigin::Construction)) &&
                 a.plane.normal.dot(b.plane.normal) < -1.0 + 1e-9 && std::abs(a.plane.offset + b.plane.offset) <= tol);
        if (!shares) continue;
        std::vector<Vec3> pts = pieces[s].vertices();
        pts.insert(pts.end(), pieces[t].vertices().begin(), pieces[t].vertices().end());
        Polyhedron hull;
        try {
          hull = Polyhedron::from_points(pts, tol);  // throws when the union's hull is not a valid block
        } catch (const InputError&) {
          continue;
        }
        double area = 0.0;
        for (int f = 0; f < int(hull.faces().size()); ++f) area += hull.face_area(f);
        if (std::abs(hull.volume() - pieces[s].volume() - pieces[t].volume()) > tol * area) continue;
        for (int f = 0; f < int(hull.faces().size()); ++f) {
          Face& hf = hull.faces()[f];
          double best = -1.0;
          for (const Polyhedron* src : {&pieces[s], &pieces[t]})
            for (int g = 0; g < int(src->faces().size()); ++g) {
              const Face& of = src->faces()[g];
              if (!same_plane(hf.plane, of.plane, tol)) continue;
              const double a = src->face_area(g);
              if (a > best) {
                best = a;
                hf.origin = of.origin;
                hf.fracture = of.fracture;
                hf.fracture_fraction = of.fracture_fraction;
              }
            }
        }
        pieces[t] = std::move(hull);
        box[t] = pieces[t].bounds();
        dead[s] = 1;
        cutter.count_merge();
        merged = true;
        break;
      }
  }
  std::vector<Polyhedron> out;
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (!dead[i]) out.push_back(std::move(pieces[i]));
  pieces = std::move(out);
}

/// Removes the convex region E = {x : n_i.x <= d_i for every plane} from the blocks. Blocks crossing
/// the boundary of E are cut by the plane of each face of E they meet (repeated until no cut is
/// possible), so every piece is inside or outside E; pieces inside are removed. Faces of the kept
/// pieces that lie on a face of E get `surface`; the other faces these cuts made are Construction
/// faces (bonded rock). Returns the removed volume [m^3].
double excavate(std::vector<Polyhedron>& blocks, const std::vector<Plane>& planes, FaceOrigin surface, Cutter& cutter) {
  const double tol = cutter.tolerance();
  const int np = int(planes.size());
  auto outside_some_plane = [&](const Polyhedron& p) {
    for (const Plane& pl : planes) {
      bool all_out = true;
      for (const Vec3& v : p.vertices()) all_out = all_out && pl.signed_distance(v) >= -tol;
      if (all_out) return true;
    }
    return false;
  };
  std::vector<Polyhedron> kept, work;
  for (Polyhedron& b : blocks) (outside_some_plane(b) ? kept : work).push_back(std::move(b));
  SplitResult r;
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < np; ++i) {
      const std::size_t n = work.size();
      for (std::size_t k = 0; k < n; ++k) {
        if (!cutter.cut(work[k], planes[i], FaceOrigin::Construction, nullptr, false, r)) continue;
        // Keep the cut only if the cut face meets (or touches, within tol) the face i of E.
        std::vector<Vec3> cap = r.below.face_polygon(r.below_cap);
        for (int j = 0; j < np && cap.size() >= 3; ++j)
          if (j != i) cap = clip_polygon(cap, Plane{planes[j].normal, planes[j].offset + tol});
        if (cap.size() < 3 || polygon_area(cap) <= 0) continue;
        work[k] = std::move(r.below);
        work.push_back(std::move(r.above));
        changed = true;
      }
    }
  }
  double removed = 0.0;
  std::vector<Polyhedron> near;  // kept pieces of the blocks that crossed the boundary of E
  for (Polyhedron& p : work) {
    const Vec3 c = p.mass_properties().centroid;
    bool inside = true;
    for (const Plane& pl : planes) inside = inside && pl.signed_distance(c) < 0;
    if (inside) {
      removed += p.volume();
      continue;
    }
    for (int f = 0; f < int(p.faces().size()); ++f) {
      Face& face = p.faces()[f];
      for (int i = 0; i < np; ++i) {
        if (!same_plane(face.plane, Plane{-planes[i].normal, -planes[i].offset}, tol)) continue;
        const Vec3 fc = p.face_centroid(f);
        bool on_e = true;
        for (int j = 0; j < np; ++j) on_e = on_e && (j == i || planes[j].signed_distance(fc) <= tol);
        if (on_e) {
          face.origin = surface;
          face.fracture = -1;
          face.fracture_fraction = 1.0;
        }
      }
    }
    near.push_back(std::move(p));
  }
  if (cutter.merges()) merge_slivers(near, cutter);
  for (Polyhedron& p : near) kept.push_back(std::move(p));
  blocks = std::move(kept);
  return removed;
}

// ---- prism domain: convex decomposition of a simple polygon (ear clipping + Hertel-Mehlhorn merge)

using Poly2 = std::vector<int>;
double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - b).y() - (b - a).y() * (c - b).x();
}

bool segments_cross(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                    const Eigen::Vector2d& s) {
  auto orient = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    const double v = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    return (v > 0) - (v < 0);
  };
  return orient(p, q, r) * orient(p, q, s) < 0 && orient(r, s, p) * orient(r, s, q) < 0;
}

std::vector<Poly2> convex_decomposition(const std::vector<Eigen::Vector2d>& pt) {
  const int n = int(pt.size());
  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) idx[i] = i;
  std::vector<Poly2> parts;
  auto inside = [&](int a, int b, int c, int p) {
    return cross2(pt[a], pt[b], pt[p]) >= 0 && cross2(pt[b], pt[c], pt[p]) >= 0 && cross2(pt[c], pt[a], pt[p]) >= 0;
  };
  while (idx.size() > 3) {
    bool found = false;
    const int m = int(idx.size());
    for (int k = 0; k < m && !found; ++k) {
      const int a = idx[(k + m - 1) % m], b = idx[k], c = idx[(k + 1) % m];
      const double cr = cross2(pt[a], pt[b], pt[c]);
      if (cr == 0) {  // collinear vertex: drop it, it adds no area
        idx.erase(idx.begin() + k);
        found = true;
        break;
      }
      if (cr < 0) continue;
      bool empty = true;
      for (int q : idx)
        if (q != a && q != b && q != c && inside(a, b, c, q)) empty = false;
      if (!empty) continue;
      parts.push_back({a, b, c});
      idx.erase(idx.begin() + k);
      found = true;
    }
    if (!found)
      throw InputError("", 0, "domain.section", "the cross-section polygon could not be triangulated (degenerate)");
  }
  if (cross2(pt[idx[0]], pt[idx[1]], pt[idx[2]]) > 0) parts.push_back(idx);
  // Hertel-Mehlhorn: remove a diagonal whenever the union of its two parts stays convex.
  auto convex = [&](const Poly2& p) {
    const int m = int(p.size());
    for (int k = 0; k < m; ++k)
      if (cross2(pt[p[k]], pt[p[(k + 1) % m]], pt[p[(k + 2) % m]]) <= 0) return false;
    return true;
  };
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < parts.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < parts.size() && !merged; ++j) {
        const Poly2 &A = parts[i], &B = parts[j];
        for (std::size_t ka = 0; ka < A.size() && !merged; ++ka) {
          const int a0 = A[ka], a1 = A[(ka + 1) % A.size()];
          auto kb = std::find(B.begin(), B.end(), a1);
          if (kb == B.end() || B[(std::size_t(kb - B.begin()) + 1) % B.size()] != a0) continue;
          // Union: A from a1 around to a0, then B from a0 around to a1 (exclusive of both ends).
          Poly2 u;
          for (std::size_t t = 0; t < A.size(); ++t) u.push_back(A[(ka + 1 + t) % A.size()]);
          const std::size_t b0 = (std::size_t(kb - B.begin()) + 1) % B.size();
          for (std::size_t t = 1; t + 1 < B.size(); ++t) u.push_back(B[(b0 + t) % B.size()]);
          if (!convex(u)) continue;
          parts[i] = u;
          parts.erase(parts.begin() + long(j));
          merged = true;
        }
      }
  }
  return parts;
}

std::vector<Polyhedron> prism_domain(const DomainSettings& d, double tol) {
  const std::vector<Vec3>& s = d.section;
  check(s.size() >= 3, "domain.section", "a cross-section needs at least 3 vertices");
  Vec3 n = polygon_normal(s);
  check(n.norm() > 0, "domain.section", "the cross-section has no area");
  n.normalize();
  const Vec3 origin = s[0];
  for (std::size_t i = 0; i < s.size(); ++i)
    check(std::abs(n.dot(s[i] - origin)) <= tol, "domain.section",
          "the cross-section is not planar (vertex " + std::to_string(i) + ")");
  check(std::abs(d.extrusion.dot(n)) > 1e-6 * d.extrusion.norm() && d.extrusion.norm() > tol, "domain.extrusion",
        "the extrusion must be a non-zero vector not parallel to the cross-section");
  const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
  std::vector<Eigen::Vector2d> pt;
  for (const Vec3& p : s) pt.emplace_back(u.dot(p - origin), v.dot(p - origin));
  const int m = int(pt.size());
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j)
      if (segments_cross(pt[i], pt[(i + 1) % m], pt[j], pt[(j + 1) % m]))
        throw InputError("", 0, "domain.section",
                         "the cross-section polygon intersects itself (edges " + std::to_string(i) + " and " +
                             std::to_string(j) + ")");
  std::vector<Polyhedron> out;
  for (const Poly2& part : convex_decomposition(pt)) {
    std::vector<Vec3> pts;
    for (int i : part) {
      pts.push_back(s[i]);
      pts.push_back(s[i] + d.extrusion);
    }
    Polyhedron p = Polyhedron::from_points(pts, tol);
    // A face is on the domain boundary if it is an end cap or lies on an edge of the section.
    for (int f = 0; f < int(p.faces().size()); ++f) {
      Face& face = p.faces()[f];
      const Vec3 c = p.face_centroid(f);
      bool boundary = std::abs(std::abs(face.plane.normal.dot(n)) - 1.0) < 1e-9;
      // Project along the extrusion onto the section plane.
      const Vec3 back = c - (n.dot(c - origin) / n.dot(d.extrusion)) * d.extrusion;
      const Eigen::Vector2d q(u.dot(back - origin), v.dot(back - origin));
      for (int e = 0; e < m && !boundary; ++e) {
        const Eigen::Vector2d a = pt[e], b = pt[(e + 1) % m];
        const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        boundary = (a + t * (b - a) - q).norm() <= tol;
      }
      if (!boundary) {
        face.origin = FaceOrigin::Construction;
        face.fracture_fraction = 0.0;
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

std::vector<Polyhedron> intact_domain(const DomainSettings& d, double tol) {
  if (d.type == "prism") return prism_domain(d, tol);
  check(d.type == "box" || d.type == "slope" || d.type == "tunnel", "domain.type",
        "expected one of \"box\", \"slope\", \"prism\", \"tunnel\", got \"" + d.type + "\"");
  check(d.min.allFinite() && d.max.allFinite() && ((d.max - d.min).array() > 0).all(), "domain.max",
        "the domain box is degenerate: max must exceed min in x, y and z");
  // Beyond this the model tolerance (relative to the domain diagonal) and the mass properties
  // (x^5 terms) overflow; no rock model comes near it.
  constexpr double kMaxDomainCoordinate = 1e9;  // [m]
  check(d.min.cwiseAbs().maxCoeff() <= kMaxDomainCoordinate && d.max.cwiseAbs().maxCoeff() <= kMaxDomainCoordinate,
        "domain.max", "domain coordinates must be within 1e9 m of the origin");
  // A box thinner than the model tolerance (relative to its diagonal) along an axis has vertices that
  // coincide within the tolerance: no block of it could pass validation. 100 tolerances leave room.
  check(((d.max - d.min).array() > 100.0 * tol).all(), "domain.max",
        "the domain box is thinner than 100 model tolerances (" + std::to_string(100.0 * tol) +
            " m) along an axis; its blocks could not be told apart from their own vertices");
  std::vector<Polyhedron> blocks{Polyhedron::box(d.min, d.max)};
  if (d.type != "slope") return blocks;
  CutStatistics scratch;
  Cutter cutter(tol, 0.0, std::numeric_limits<double>::infinity(), SliverAction::Report, scratch);
  SplitResult r;
  const Vec3 nu = normal_from_dip(d.upper_dip, d.upper_dip_direction);
  const Plane upper{nu, nu.dot(d.upper_point)};
  if (cutter.cut(blocks[0], upper, FaceOrigin::Domain, nullptr, false, r)) {
    blocks[0] = std::move(r.below);
  } else {
    check(upper.signed_distance(blocks[0].mass_properties().centroid) < 0, "domain.upper_point",
          "the upper face lies below the whole domain");
  }
  const Vec3 nf = normal_from_dip(d.face_dip, d.face_dip_direction);
  const Plane face{nf, nf.dot(d.face_point)};
  if (std::isinf(d.toe_elevation)) {
    if (cutter.cut(blocks[0], face, FaceOrigin::Domain, nullptr, false, r)) blocks[0] = std::move(r.below);
    else
      check(face.signed_distance(blocks[0].mass_properties().centroid) < 0, "domain.face_point",
            "the slope face leaves no rock in the domain");
  } else {
    excavate(blocks, {Plane{-nf, -face.offset}, Plane{-Vec3::UnitZ(), -d.toe_elevation}}, FaceOrigin::Domain, cutter);
  }
  check(!blocks.empty(), "domain.face_point", "the slope face leaves no rock in the domain");
  return blocks;
}

Model cut(const ModelSettings& s, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  Model model;
  CutStatistics& st = model.stats;
  check(s.cut.tolerance > 0 && s.cut.tolerance < 1e-3, "cut.tolerance", "relative tolerance must be in (0, 1e-3)");
  const double tol = model_tolerance(s);
  model.tolerance = tol;
  std::vector<Polyhedron> blocks = intact_domain(s.domain, tol);
  for (const Polyhedron& b : blocks) st.intact_volume += b.volume();
  check(st.intact_volume > 0, "domain", "the intact domain has no volume");
  model.fractures = generate_fractures(s, seed);
  {
    // Cells of an arrangement of parallel families with n_k planes each, all meeting inside the domain:
    // 1 + sum n_k + sum_{k<l} n_k n_l + sum_{k<l<m} n_k n_l n_m (an upper bound, exact for a box cut by
    // three persistent sets). Checked before cutting so that a spacing typo is refused, not run out of memory.
    std::vector<double> n(s.joint_sets.size(), 0.0);
    for (const Fracture& f : model.fractures)
      if (f.joint_set >= 0) n[std::size_t(f.joint_set)] += 1.0;
    double e1 = 0, e2 = 0, e3 = 0;  // elementary symmetric sums of n
    for (double x : n) {
      e3 += e2 * x;
      e2 += e1 * x;
      e1 += x;
    }
    const double estimate = 1.0 + e1 + e2 + e3;
    if (estimate > s.cut.max_blocks)
      throw InputError(
          "", 0, "cut.max_blocks",
          "the joint sets would cut the domain into up to " + std::to_string(static_cast<long long>(estimate)) +
              " blocks, more than cut.max_blocks = " + std::to_string(static_cast<long long>(s.cut.max_blocks)) +
              "; increase the spacings or raise cut.max_blocks");
  }

  Cutter cutter(tol, s.cut.min_volume * st.intact_volume, s.cut.max_aspect, s.cut.sliver_action, st);
  Aabb dom;
  for (const Polyhedron& b : blocks) {
    const Aabb bb = b.bounds();
    dom.extend(bb.min);
    dom.extend(bb.max);
  }
  const Vec3 centre = 0.5 * (dom.min + dom.max);
  const double radius = 0.5 * dom.size().norm() + tol;
  for (std::size_t k = 0; k < s.joint_sets.size(); ++k) {
    std::vector<int> set;
    for (const Fracture& f : model.fractures)
      if (f.joint_set == int(k)) set.push_back(f.id);
    cut_joint_set(blocks, model.fractures, set, normal_from_dip(s.joint_sets[k].dip, s.joint_sets[k].dip_direction),
                  centre, radius, cutter);
  }
  cut_fractures(blocks, model.fractures, dom, cutter);
  if (s.domain.type == "tunnel") {
    check(s.domain.tunnel.has_value(), "domain.tunnel", "a tunnel domain needs a [domain.tunnel] table");
    st.excavated_volume = excavate(blocks, tunnel_planes(*s.domain.tunnel), FaceOrigin::Excavation, cutter);
    check(st.excavated_volume > 0, "domain.tunnel.center", "the tunnel does not pass through the domain");
    check(!blocks.empty(), "domain.tunnel",
          "the tunnel removes the whole domain (excavated " + std::to_string(st.excavated_volume) + " m^3 of " +
              std::to_string(st.intact_volume) + " m^3): its section is larger than the domain's cross-section");
  }

  // Open-fracture fraction of every fracture face from its own polygon (a face split by later cuts
  // inherits its parent's value until here).
  for (Polyhedron& b : blocks)
    for (int f = 0; f < int(b.faces().size()); ++f) {
      Face& face = b.faces()[f];
      if (face.origin == FaceOrigin::Fracture && face.fracture >= 0)
        face.fracture_fraction = fracture_fraction(model.fractures[face.fracture], b.face_polygon(f));
    }
  st.volume_min = blocks.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const double v = blocks[i].volume();
    st.volume_total += v;
    st.volume_min = std::min(st.volume_min, v);
    st.volume_max = std::max(st.volume_max, v);
    st.faces_total += long(blocks[i].faces().size());
    if (cutter.is_sliver(blocks[i])) st.sliver_blocks.push_back(int(i));
  }
  st.slivers_reported = int(st.sliver_blocks.size());
  model.blocks = std::move(blocks);
  st.cut_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return model;
}

}  // namespace talus::blocks
