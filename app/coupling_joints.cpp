#include <algorithm>
#include <map>
#include <stdexcept>

#include "app/coupling.hpp"
#include "app/stage.hpp"
#include "blocks/polygon.hpp"
#include "engine/contacts.hpp"
#include "engine/scene.hpp"

namespace talus::app {

namespace {

std::uint64_t block_key(BodyId a, BodyId b) {
  return (std::uint64_t(std::uint32_t(std::min(a, b))) << 32) | std::uint32_t(std::max(a, b));
}

/// Where the material point at `x0` of block i (its position when the run started) is now [m].
Vec3 moved(const engine::World& w, BodyId i, const Vec3& x0) {
  const Vec3 c0 = w.position(i) - w.displacement(i);
  return w.position(i) + w.rotation_since_start(i) * (x0 - c0);
}

/// The largest normal stiffness of the laws of `c` [Pa/m]: the platens' default.
double largest_normal_stiffness(const std::vector<joints::JointSettings>& laws, const joints::JointSettings& joint) {
  double k = 0.0;
  auto of = [](const joints::JointSettings& j) {
    return std::max(j.normal_stiffness, j.model == "barton_bandis" ? j.bb_initial_normal_stiffness : 0.0);
  };
  for (const joints::JointSettings& j : laws) k = std::max(k, of(j));
  return std::max(k, of(joint));
}

/// The closure the in-situ normal stress sigma_n [Pa] gives a new sub-contact of `law` at zero overlap (the
/// normal_shift joints::set_initial_stress writes) [m]; 0 for the laws without one.
double in_situ_closure(const joints::JointLaw& law, double sigma_n) {
  joints::ContactKinematics k;
  k.area = 1.0;
  joints::ContactHistory h;
  return joints::set_initial_stress(law, k, sigma_n, Vec3::Zero(), h) ? h.normal_shift : 0.0;
}

}  // namespace

JointStates::JointStates(const blocks::Model& model, const flow::FaceMap& map, const io::Case& c)
    : model_(model), map_(map), initial_stress_(c.mechanics.initial_stress) {
  laws_.push_back(joints::make_joint_law(c.joint));
  for (const joints::JointSettings& j : contact_settings(c, &model).fracture_joint) {
    laws_.push_back(joints::make_joint_law(j));
    laws_.push_back(joints::make_bridge_law(j));
  }
  for (std::size_t p = 0; p < map.pairs.size(); ++p)
    pair_of_blocks_.emplace(block_key(map.pairs[p].lower, map.pairs[p].upper), int(p));
}

int JointStates::law_of(const engine::World& world, BodyId a, BodyId b, std::uint64_t feature) const {
  const int fractures = int(laws_.size() - 1) / 2;
  const auto face_law = [&](BodyId body, std::uint32_t half) {
    if ((half >> 30) != std::uint32_t(contact::FeatureKind::Face)) return -1;
    const std::vector<blocks::Face>& faces = world.local_shape(body).faces();
    const std::uint32_t f = half & 0x3fffffffu;
    if (f >= faces.size()) return -1;
    const blocks::Face& face = faces[f];
    return face.fracture >= 0 && face.fracture < fractures ? 1 + 2 * face.fracture + (face.on_rock_bridge() ? 1 : 0)
                                                           : 0;
  };
  const int la = face_law(a, std::uint32_t(feature >> 32));
  if (la > 0) return la;
  const int lb = face_law(b, std::uint32_t(feature & 0xffffffffu));
  return lb > 0 ? lb : 0;
}

std::vector<flow::PairState> JointStates::read(const engine::World& world) const {
  const auto* contacts = dynamic_cast<const engine::ContactModel*>(world.interactions());
  if (!contacts) throw std::logic_error("JointStates::read: the world has no contact model");
  const engine::SubContactArrays& sc = contacts->sub_contacts();
  const auto in_situ = [&](const joints::JointLaw& law, const Vec3& n) {
    return initial_stress_ ? in_situ_closure(law, joints::joint_stress_from_tensor(*initial_stress_, n).sigma_n) : 0.0;
  };
  std::vector<std::vector<flow::SubContactState>> of(map_.pairs.size());
  for (std::size_t s = 0; s < sc.size(); ++s) {
    const auto it = pair_of_blocks_.find(block_key(sc.a[s], sc.b[s]));
    if (it == pair_of_blocks_.end()) continue;
    const joints::JointLaw& law = laws_[std::size_t(law_of(world, sc.a[s], sc.b[s], sc.feature[s]))];
    const joints::JointOpening n = joints::opening(law, sc.overlap[s], sc.history[s]);
    of[std::size_t(it->second)].push_back({sc.area[s], n.closure, n.dilation, (sc.events[s] & joints::kSlipping) != 0});
  }
  std::vector<flow::PairState> out(map_.pairs.size());
  open_pairs_ = 0;
  for (std::size_t p = 0; p < out.size(); ++p) {
    const flow::FacePair& fp = map_.pairs[p];
    double opening = 0.0, closure0 = 0.0;
    if (of[p].empty()) {
      ++open_pairs_;
      const Vec3 n = world.rotation_since_start(fp.lower) * fp.normal;
      opening = n.dot(moved(world, fp.upper, fp.centroid) - moved(world, fp.lower, fp.centroid));
      const blocks::Face& face = model_.blocks[std::size_t(fp.lower)].faces()[std::size_t(fp.lower_face)];
      closure0 = in_situ(laws_[std::size_t(1 + 2 * fp.fracture + (face.on_rock_bridge() ? 1 : 0))], fp.normal);
    }
    out[p] = flow::pair_state(of[p], opening, closure0);
  }
  return out;
}

std::vector<engine::BoundaryFaceLoad> JointStates::with_pressure(std::vector<engine::BoundaryFaceLoad> loads,
                                                                 std::span<const double> pair_pressure) const {
  std::map<std::pair<BodyId, int>, double> force;  // per block face: sum of p x open area [N]
  for (std::size_t p = 0; p < map_.pairs.size(); ++p) {
    const flow::FacePair& fp = map_.pairs[p];
    const double f = pair_pressure[p] * fp.open_area;
    if (f == 0.0) continue;
    force[{fp.lower, fp.lower_face}] += f;
    force[{fp.upper, fp.upper_face}] += f;
  }
  for (const auto& [face, f] : force) {
    const blocks::Polyhedron& b = model_.blocks[std::size_t(face.first)];
    std::vector<Vec3> poly;
    for (int v : b.faces()[std::size_t(face.second)].loop) poly.push_back(b.vertices()[std::size_t(v)]);
    engine::BoundaryFaceLoad l;
    l.body = face.first;
    l.face = face.second;
    l.kind = engine::BoundaryLoadKind::Pressure;
    l.pressure = f / blocks::polygon_area(poly);
    loads.push_back(l);
  }
  return loads;
}

engine::World build_study_world(const blocks::Model& model, const io::Case& c) {
  engine::World w(c.mechanics.gravity);
  for (std::size_t i = 0; i < model.blocks.size(); ++i) {
    engine::BodyDefinition d;
    d.shape = model.blocks[i];
    d.density = c.rock.density;
    d.name = "block" + std::to_string(i);
    w.add_body(d);
  }
  engine::ContactModelSettings cs = contact_settings(c, &model);
  // The platens' faces belong to a fracture id of their own, whose law is frictionless.
  const FractureId platen = FractureId(cs.fracture_joint.size());
  joints::JointSettings law = c.joint;
  law.model = "coulomb";
  law.normal_stiffness = c.flow.coupling.platen_stiffness > 0 ? c.flow.coupling.platen_stiffness
                                                              : largest_normal_stiffness(cs.fracture_joint, c.joint);
  law.shear_stiffness = law.normal_stiffness;
  law.friction_angle = 0.0;
  law.residual_friction_angle = 0.0;
  law.cohesion = law.residual_cohesion = 0.0;
  law.tensile_strength = law.residual_tensile_strength = 0.0;
  law.dilation_angle = 0.0;
  cs.fracture_joint.push_back(law);
  const Vec3 lo = c.model.domain.min, hi = c.model.domain.max, size = hi - lo;
  const double thickness = 0.1 * size.minCoeff();
  for (int axis = 0; axis < 3; ++axis) {
    // Wider than the box on every side: blocks moving outwards stay on it, and no edge of a platen lies on an
    // edge of the box (an edge-edge sub-contact there would follow [joint], with friction, not the platen law).
    Vec3 a = lo - 0.25 * size, b = hi + 0.25 * size;
    a[axis] = lo[axis] - thickness;
    b[axis] = lo[axis];
    const blocks::Polyhedron box = blocks::Polyhedron::box(a, b);
    std::vector<blocks::Face> faces = box.faces();
    for (blocks::Face& f : faces) f.fracture = platen, f.fracture_fraction = 1.0;
    engine::BodyDefinition d;
    d.shape = blocks::Polyhedron(box.vertices(), faces);
    d.density = c.rock.density;
    d.fixed = true;
    d.name = std::string("platen_") + "xyz"[axis] + "-";
    w.add_body(d);
  }
  engine::install_contacts(w, cs);
  return w;
}

StressFaces stress_faces(const engine::World& world, const blocks::Model& model, const io::Case& c) {
  StressFaces out;
  for (int axis = 0; axis < 3; ++axis) {
    engine::BoundarySettings b;
    b.point = c.model.domain.max;
    b.normal = Vec3::Unit(axis);
    b.tolerance = std::max(1e-6, 10.0 * model.tolerance);
    b.kind = engine::BoundaryLoadKind::Pressure;
    b.pressure = 1.0;
    b.file = c.file;
    b.key = "flow.coupling";
    out[std::size_t(axis)] = engine::select_boundary_faces(world, {b});
  }
  return out;
}

std::vector<engine::BoundaryFaceLoad> stress_loads(const StressFaces& faces, const Vec3& sigma) {
  std::vector<engine::BoundaryFaceLoad> loads;
  for (int axis = 0; axis < 3; ++axis)
    if (sigma[axis] != 0.0)
      for (engine::BoundaryFaceLoad l : faces[std::size_t(axis)]) {
        l.pressure = sigma[axis];
        loads.push_back(l);
      }
  return loads;
}

}  // namespace talus::app
