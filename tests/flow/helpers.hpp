#pragma once
// Fractures for the flow tests.
#include <vector>

#include "blocks/model.hpp"
#include "core/orientation.hpp"

namespace talus::flow::test {

inline blocks::Fracture polygon_fracture(std::vector<Vec3> poly, double aperture = 1e-4) {
  blocks::Fracture f;
  Vec3 n = (poly[1] - poly[0]).cross(poly[2] - poly[0]).normalized();
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : poly) c += p;
  c /= double(poly.size());
  f.plane = {n, n.dot(c)};
  f.center = c;
  f.polygon = std::move(poly);
  f.shape = blocks::FractureShape::Polygon;
  f.aperture = aperture;
  return f;
}

inline blocks::Fracture disc(const Vec3& c, double r, const Vec3& normal, double aperture = 1e-4) {
  blocks::Fracture f;
  const Vec3 n = normal.normalized();
  f.plane = {n, n.dot(c)};
  f.center = c;
  f.radius = r;
  f.shape = blocks::FractureShape::Disc;
  f.aperture = aperture;
  return f;
}

inline blocks::Fracture plane(const Vec3& point, const Vec3& normal, double aperture = 1e-4) {
  blocks::Fracture f;
  const Vec3 n = normal.normalized();
  f.plane = {n, n.dot(point)};
  f.center = point;
  f.shape = blocks::FractureShape::Persistent;
  f.aperture = aperture;
  return f;
}

inline std::vector<blocks::Fracture> with_ids(std::vector<blocks::Fracture> v) {
  for (std::size_t i = 0; i < v.size(); ++i) v[i].id = FractureId(i);
  return v;
}

}  // namespace talus::flow::test
