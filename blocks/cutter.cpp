// The cutter (docs/blocks.md): intact domain -> joint sets -> explicit fractures and DFN -> excavation
// -> face fractions, sliver report and statistics.
#include "blocks/cutter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "blocks/cut_steps.hpp"
#include "blocks/polygon.hpp"
#include "core/error.hpp"
#include "core/orientation.hpp"
#include "core/timer.hpp"

namespace talus::blocks {

namespace {

void check(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw InputError("", 0, key, what);
}

struct Piece {
  Polyhedron poly;
  double lo = 0.0, hi = 0.0;  // extent along the sweep direction [m]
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

bool same_plane(const Plane& a, const Plane& b, double tol) {
  return a.normal.dot(b.normal) > 1.0 - 1e-9 && std::abs(a.offset - b.offset) <= tol;
}

/// The key of the piece appended in round `round` from the piece of key `parent`.
detail::CutKey child_key(std::int32_t round, const detail::CutKey& parent) {
  detail::CutKey k;
  k.reserve(parent.size() + 1);
  k.push_back(round);
  k.insert(k.end(), parent.begin(), parent.end());
  return k;
}

}  // namespace

namespace detail {

bool Cutter::is_sliver(const Polyhedron& p) const {
  if (p.volume() < min_volume_) return true;
  return std::isfinite(max_aspect_) && p.aspect_ratio() > max_aspect_;
}

bool Cutter::cut(const Polyhedron& b, const Plane& plane, FaceOrigin origin, const Fracture* fracture, bool allow_uncut,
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

JointSetSweep::JointSetSweep(const std::vector<Fracture>& fractures, int set, const Vec3& m, const CutStart& start)
    : fractures_(fractures), m_(m) {
  for (const Fracture& f : fractures) {
    if (f.joint_set != set) continue;
    const Plane& p = f.plane;
    // Points of plane p within the sphere (centre, radius) that bounds the domain: m.x spans
    // m.x0 +- radius |m - (m.n) n|, x0 the projection of the centre on the plane.
    const Vec3 x0 = start.centre - p.signed_distance(start.centre) * p.normal;
    const double half = start.radius * (m - m.dot(p.normal) * p.normal).norm();
    spans_.push_back({m.dot(x0) - half, m.dot(x0) + half, f.id});
    width_ = std::max(width_, 2 * half);
  }
  std::sort(spans_.begin(), spans_.end(), [](const Span& x, const Span& y) { return x.a < y.a; });
}

void JointSetSweep::cut_block(Polyhedron block, Cutter& cutter, std::vector<Polyhedron>& out) const {
  if (spans_.empty()) {
    out.push_back(std::move(block));
    return;
  }
  const double tol = cutter.tolerance();
  const Vec3& m = m_;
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
  active.push_back({std::move(block), 0, 0});
  extent(active[0]);
  auto first = std::lower_bound(spans_.begin(), spans_.end(), active[0].lo - width_ - tol,
                                [](const Span& s, double x) { return s.a < x; });
  const double top = active[0].hi + tol;
  for (auto it = first; it != spans_.end() && it->a <= top; ++it) {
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
    const Fracture& f = fractures_[it->fracture];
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

FractureIndex::FractureIndex(const std::vector<Fracture>& fractures, const Aabb& domain, double tol) {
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

void FractureIndex::query(const Aabb& b, std::vector<int>& out) const {
  out = global_;
  for_cells(b, [&](std::size_t c) { out.insert(out.end(), cells_[c].begin(), cells_[c].end()); });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

template <class F>
void FractureIndex::for_cells(const Aabb& b, F&& f) const {
  int lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::clamp(int(std::floor((b.min[k] - lo_[k]) / h_)), 0, n_[k] - 1);
    hi[k] = std::clamp(int(std::floor((b.max[k] - lo_[k]) / h_)), 0, n_[k] - 1);
  }
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) f((std::size_t(i) * n_[1] + j) * n_[2] + k);
}

FractureRounds::FractureRounds(Polyhedron block, const FractureIndex& index) {
  index.query(block.bounds(), candidates);
  bounds.push_back(block.bounds());
  pieces.push_back(std::move(block));
}

FractureRounds::FractureRounds(Polyhedron piece, CutKey key, std::vector<int> candidates, std::size_t next)
    : keys{std::move(key)}, candidates(std::move(candidates)), next(next) {
  bounds.push_back(piece.bounds());
  pieces.push_back(std::move(piece));
}

void FractureRounds::run(const std::vector<Fracture>& fractures, Cutter& cutter, std::size_t until) {
  SplitResult r;
  for (; next < std::min(until, candidates.size()); ++next) {
    const Fracture& f = fractures[candidates[next]];
    const Aabb fb = fracture_bounds(f, cutter.tolerance());
    const std::size_t n = pieces.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (!bounds[i].overlaps(fb)) continue;
      if (!cutter.cut(pieces[i], f.plane, FaceOrigin::Fracture, &f, true, r)) continue;
      pieces[i] = std::move(r.below);
      bounds[i] = pieces[i].bounds();
      bounds.push_back(r.above.bounds());
      pieces.push_back(std::move(r.above));
      if (!keys.empty()) keys.push_back(child_key(std::int32_t(next), keys[i]));
    }
  }
}

bool Excavation::clear_of(const Polyhedron& p) const {
  for (const Plane& pl : planes_) {
    bool all_out = true;
    for (const Vec3& v : p.vertices()) all_out = all_out && pl.signed_distance(v) >= -tol_;
    if (all_out) return true;
  }
  return false;
}

void Excavation::cut(std::vector<Polyhedron>& work, std::vector<CutKey>* keys, Cutter& cutter) const {
  const int np = int(planes_.size());
  SplitResult r;
  std::int32_t round = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < np; ++i, ++round) {
      const std::size_t n = work.size();
      for (std::size_t k = 0; k < n; ++k) {
        if (!cutter.cut(work[k], planes_[i], FaceOrigin::Construction, nullptr, false, r)) continue;
        // Keep the cut only if the cut face meets (or touches, within tol) the face i of E.
        std::vector<Vec3> cap = r.below.face_polygon(r.below_cap);
        for (int j = 0; j < np && cap.size() >= 3; ++j)
          if (j != i) cap = clip_polygon(cap, Plane{planes_[j].normal, planes_[j].offset + tol_});
        if (cap.size() < 3 || polygon_area(cap) <= 0) continue;
        work[k] = std::move(r.below);
        work.push_back(std::move(r.above));
        if (keys) keys->push_back(child_key(round, (*keys)[k]));
        changed = true;
      }
    }
  }
}

bool Excavation::inside(const Polyhedron& p) const {
  const Vec3 c = p.mass_properties().centroid;
  bool in = true;
  for (const Plane& pl : planes_) in = in && pl.signed_distance(c) < 0;
  return in;
}

void Excavation::tag_surface(Polyhedron& p) const {
  const int np = int(planes_.size());
  for (int f = 0; f < int(p.faces().size()); ++f) {
    Face& face = p.faces()[f];
    for (int i = 0; i < np; ++i) {
      if (!same_plane(face.plane, Plane{-planes_[i].normal, -planes_[i].offset}, tol_)) continue;
      const Vec3 fc = p.face_centroid(f);
      bool on_e = true;
      for (int j = 0; j < np; ++j) on_e = on_e && (j == i || planes_[j].signed_distance(fc) <= tol_);
      if (on_e) {
        face.origin = surface_;
        face.fracture = -1;
        face.fracture_fraction = 1.0;
      }
    }
  }
}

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

}  // namespace detail

namespace {

using detail::Cutter;

/// Removes the excavation `e` from the blocks (detail::Excavation). Returns the removed volume [m^3].
double excavate(std::vector<Polyhedron>& blocks, const detail::Excavation& e, Cutter& cutter) {
  std::vector<Polyhedron> kept, work;
  for (Polyhedron& b : blocks) (e.clear_of(b) ? kept : work).push_back(std::move(b));
  e.cut(work, nullptr, cutter);
  double removed = 0.0;
  std::vector<Polyhedron> near;  // kept pieces of the blocks that crossed the boundary of E
  for (Polyhedron& p : work) {
    if (e.inside(p)) {
      removed += p.volume();
      continue;
    }
    e.tag_surface(p);
    near.push_back(std::move(p));
  }
  if (cutter.merges()) detail::merge_slivers(near, cutter);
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
    excavate(blocks,
             detail::Excavation({Plane{-nf, -face.offset}, Plane{-Vec3::UnitZ(), -d.toe_elevation}}, FaceOrigin::Domain,
                                tol),
             cutter);
  }
  check(!blocks.empty(), "domain.face_point", "the slope face leaves no rock in the domain");
  return blocks;
}

namespace detail {

CutStart start_cut(const ModelSettings& s, std::uint64_t seed, Model& model) {
  CutStatistics& st = model.stats;
  check(s.cut.tolerance > 0 && s.cut.tolerance < 1e-3, "cut.tolerance", "relative tolerance must be in (0, 1e-3)");
  CutStart c;
  c.tolerance = model_tolerance(s);
  model.tolerance = c.tolerance;
  c.blocks = intact_domain(s.domain, c.tolerance);
  for (const Polyhedron& b : c.blocks) st.intact_volume += b.volume();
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
  for (const Polyhedron& b : c.blocks) {
    const Aabb bb = b.bounds();
    c.domain.extend(bb.min);
    c.domain.extend(bb.max);
  }
  c.centre = 0.5 * (c.domain.min + c.domain.max);
  c.radius = 0.5 * c.domain.size().norm() + c.tolerance;
  return c;
}

Cutter make_cutter(const ModelSettings& s, Model& model) {
  return Cutter(model.tolerance, s.cut.min_volume * model.stats.intact_volume, s.cut.max_aspect, s.cut.sliver_action,
                model.stats);
}

void set_face_fractions(Polyhedron& b, const std::vector<Fracture>& fractures) {
  for (int f = 0; f < int(b.faces().size()); ++f) {
    Face& face = b.faces()[f];
    if (face.origin == FaceOrigin::Fracture && face.fracture >= 0)
      face.fracture_fraction = fracture_fraction(fractures[face.fracture], b.face_polygon(f));
  }
}

void finish_model(Model& model, std::vector<Polyhedron> blocks, const Cutter& cutter, double seconds) {
  CutStatistics& st = model.stats;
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
  st.cut_seconds = seconds;
}

}  // namespace detail

Model cut(const ModelSettings& s, std::uint64_t seed) {
  const Stopwatch clock;
  Model model;
  detail::CutStart start = detail::start_cut(s, seed, model);
  Cutter cutter = detail::make_cutter(s, model);
  std::vector<Polyhedron> blocks = std::move(start.blocks);
  for (std::size_t k = 0; k < s.joint_sets.size(); ++k) {
    const detail::JointSetSweep sweep(model.fractures, int(k),
                                      normal_from_dip(s.joint_sets[k].dip, s.joint_sets[k].dip_direction), start);
    if (sweep.empty()) continue;
    std::vector<Polyhedron> out;
    out.reserve(blocks.size() * 2);
    for (Polyhedron& b : blocks) sweep.cut_block(std::move(b), cutter, out);
    blocks = std::move(out);
  }
  {
    // Block by block: a block's cuts do not depend on other blocks, so this equals cutting fracture by fracture.
    const detail::FractureIndex index(model.fractures, start.domain, cutter.tolerance());
    std::vector<Polyhedron> out;
    out.reserve(blocks.size());
    for (Polyhedron& b : blocks) {
      detail::FractureRounds r(std::move(b), index);
      r.run(model.fractures, cutter, r.candidates.size());
      for (Polyhedron& p : r.pieces) out.push_back(std::move(p));
    }
    blocks = std::move(out);
  }
  if (s.domain.type == "tunnel") {
    check(s.domain.tunnel.has_value(), "domain.tunnel", "a tunnel domain needs a [domain.tunnel] table");
    const detail::Excavation e(tunnel_planes(*s.domain.tunnel), FaceOrigin::Excavation, cutter.tolerance());
    model.stats.excavated_volume = excavate(blocks, e, cutter);
    check(model.stats.excavated_volume > 0, "domain.tunnel.center", "the tunnel does not pass through the domain");
    check(!blocks.empty(), "domain.tunnel",
          "the tunnel removes the whole domain (excavated " + std::to_string(model.stats.excavated_volume) +
              " m^3 of " + std::to_string(model.stats.intact_volume) +
              " m^3): its section is larger than the domain's cross-section");
  }
  for (Polyhedron& b : blocks) detail::set_face_fractions(b, model.fractures);
  detail::finish_model(model, std::move(blocks), cutter, clock.seconds());
  return model;
}

}  // namespace talus::blocks
