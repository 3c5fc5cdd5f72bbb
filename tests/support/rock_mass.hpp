#pragma once
// The throughput scene (docs/performance/engine.md, "The scenes"), shared by the tests and the benchmarks:
// a dense jointed rock mass relaxing under gravity. A box of
// (n x n x n) m cut by three persistent joint sets of 1 m spacing into about n^3 blocks; the blocks of the
// bottom layer (those with a domain face looking down) are fixed, all others are free, the sides are free
// surfaces. The blocks start exactly touching (the cut leaves no gaps and no overlaps) and unloaded; gravity
// then closes the joints by micrometres (the 21 free blocks of a column load its lowest joint to 0.54 MPa,
// 54 um of closure at kn = 1e10 Pa/m) and local damping 0.8 takes the mass to equilibrium.
//
// The three joint sets are orthogonal (dip 0; dip 90 towards 0 and 90 deg), so the blocks are unit cubes.
// Oblique sets would leave wedges along the domain faces that cut the automatic time step by 12x even with
// sliver control, so the scene would measure the wedges rather than the step.
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

#include "blocks/cutter.hpp"
#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "engine/world.hpp"

namespace talus::engine::scenes {

struct RockMassScene {
  World world;
  int free_blocks = 0;
};

inline blocks::ModelSettings rock_mass_model(int n) {
  blocks::ModelSettings m;
  m.domain.type = "box";
  m.domain.min = Vec3::Zero();
  m.domain.max = Vec3::Constant(double(n));
  m.joint_sets.resize(3);  // filled in place: GCC 12 warns falsely on push_back of this struct
  const double dips[3][2] = {{0.0, 0.0}, {90.0, 0.0}, {90.0, 90.0}};  // dip, dip direction [deg]
  for (int k = 0; k < 3; ++k) {
    blocks::JointSetSettings& j = m.joint_sets[static_cast<std::size_t>(k)];
    j.dip = dips[k][0];
    j.dip_direction = dips[k][1];
    j.spacing = 1.0;
    j.origin = Vec3::Zero();  // planes at integer coordinates: exactly n^3 unit cubes
  }
  return m;
}

inline RockMassScene rock_mass_scene(int n, double density = 2600.0) {
  const blocks::Model model = blocks::cut(rock_mass_model(n), 1);
  RockMassScene out{World(Vec3(0, 0, -9.81)), 0};
  for (std::size_t i = 0; i < model.blocks.size(); ++i) {
    BodyDefinition d;
    d.shape = model.blocks[i];
    d.density = density;
    for (const blocks::Face& f : d.shape.faces())
      if (f.origin == blocks::FaceOrigin::Domain && f.plane.normal.z() < -0.5) d.fixed = true;
    if (!d.fixed) ++out.free_blocks;
    out.world.add_body(d);
  }
  return out;
}

/// The scene's joints: LinearCoulomb kn = 1e10 Pa/m, ks = 1e9 Pa/m, friction 30 deg, no cohesion;
/// `update_distance` is ContactModelSettings::geometry_update_distance [m].
inline ContactModelSettings rock_mass_contacts(double update_distance) {
  ContactModelSettings cs;
  cs.joint.normal_stiffness = 1e10;
  cs.joint.shear_stiffness = 1e9;
  cs.joint.friction_angle = 30.0;
  cs.geometry_update_distance = update_distance;
  return cs;
}

/// The relaxation of the accuracy checks: local damping 0.8, unbalanced-force ratios 2e-5 (max) and 2e-6 (mean),
/// gravity at once (initialisation None, as the figures of docs/performance/engine.md were taken).
inline MechanicsSettings rock_mass_relaxation(std::int64_t max_steps) {
  MechanicsSettings m;
  m.initialisation = Initialisation::None;
  m.ratio_max = 2e-5;
  m.ratio_mean = 2e-6;
  m.max_steps = max_steps;
  return m;
}

/// Closed-form elastic energy of the relaxed n^3 mass of unit cubes [J]: each horizontal joint with j free
/// blocks above carries F = j m g on 1 m^2 and stores F^2 / (2 kn); vertical joints and the edge and corner
/// contacts carry nothing (the columns do not push sideways).
inline double rock_mass_closed_form_energy(int n, double density, double normal_stiffness) {
  const double mg = density * 9.81;
  double column = 0.0;
  for (int j = 1; j < n; ++j) column += (j * mg) * (j * mg) / (2.0 * normal_stiffness);
  return column * n * n;
}

/// Vertical force of each horizontal face-face joint above the fixed layer (normal along z, at z = 1),
/// summed over its sub-contacts, by pair [N]. Its closed form is (n - 1) m g.
inline std::map<std::pair<BodyId, BodyId>, double> lowest_joint_forces(const SubContactArrays& sc) {
  std::map<std::pair<BodyId, BodyId>, double> force;
  for (std::size_t s = 0; s < sc.size(); ++s)
    if (sc.type[s] == contact::ContactType::FaceFace && std::abs(sc.normal[s].z()) > 0.99 &&
        std::abs(sc.point[s].z() - 1.0) < 1e-3)
      force[{sc.a[s], sc.b[s]}] += std::abs(sc.force[s].z());
  return force;
}

}  // namespace talus::engine::scenes
