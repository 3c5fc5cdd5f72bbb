// Case reader for the sections owned by joints/, contact/ and engine/: [joint], [contact], [rock], [mechanics],
// [[boundary]], [[block]]. Every key is documented in docs/cases/joints.md ([joint]), docs/cases/contact.md ([contact]) and
// docs/cases/engine.md (the others).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "contact/settings.hpp"
#include "core/simd/dispatch.hpp"
#include "engine/scene.hpp"
#include "io/read_sections.hpp"
#include "joints/joint_law.hpp"

namespace talus::io {

namespace {

const Range kAngle = Range::half_open(0.0, 90.0);
const Range kPositive = Range::positive();
const Range kNonNegative = Range::non_negative();

void read_joint(CaseTable& t, joints::JointSettings& j) {
  j.model = t.choice("model", j.model, {"coulomb", "barton_bandis", "continuously_yielding", "bandis_coulomb"});
  j.normal_stiffness = t.number("normal_stiffness", j.normal_stiffness, kPositive);
  j.shear_stiffness = t.number("shear_stiffness", j.shear_stiffness, kPositive);
  j.friction_angle = t.number("friction_angle", j.friction_angle, kAngle);
  j.cohesion = t.number("cohesion", j.cohesion, kNonNegative);
  j.tensile_strength = t.number("tensile_strength", j.tensile_strength, kNonNegative);
  if (t.has("residual_friction_angle")) j.residual_friction_angle = t.number("residual_friction_angle", kAngle);
  j.residual_cohesion = t.number("residual_cohesion", j.residual_cohesion, kNonNegative);
  j.residual_tensile_strength = t.number("residual_tensile_strength", j.residual_tensile_strength, kNonNegative);
  j.dilation_angle = t.number("dilation_angle", j.dilation_angle, kAngle);
  j.dilation_limit = t.number("dilation_limit", j.dilation_limit, kNonNegative);
  j.bb_initial_normal_stiffness = t.number("bb_initial_normal_stiffness", j.bb_initial_normal_stiffness, kPositive);
  j.bb_max_closure = t.number("bb_max_closure", j.bb_max_closure, kPositive);
  j.jrc = t.number("jrc", j.jrc, Range::closed(0.0, 20.0));
  j.jcs = t.number("jcs", j.jcs, kPositive);
  if (t.has("residual_jrc")) j.residual_jrc = t.number("residual_jrc", Range::closed(0.0, 20.0));
  j.max_friction_angle = t.number("max_friction_angle", j.max_friction_angle, kAngle);
  j.cy_normal_coefficient = t.number("cy_normal_coefficient", j.cy_normal_coefficient, kPositive);
  j.cy_normal_exponent = t.number("cy_normal_exponent", j.cy_normal_exponent, Range::half_open(0.0, 1.0));
  j.cy_shear_coefficient = t.number("cy_shear_coefficient", j.cy_shear_coefficient, kPositive);
  j.cy_shear_exponent = t.number("cy_shear_exponent", j.cy_shear_exponent, Range::half_open(0.0, 1.0));
  j.initial_friction_angle = t.number("initial_friction_angle", j.initial_friction_angle, kAngle);
  j.roughness = t.number("roughness", j.roughness, kPositive);
  if (t.has("bridge_normal_stiffness")) j.bridge_normal_stiffness = t.number("bridge_normal_stiffness", kPositive);
  if (t.has("bridge_shear_stiffness")) j.bridge_shear_stiffness = t.number("bridge_shear_stiffness", kPositive);
  j.bridge_tensile_strength = t.number("bridge_tensile_strength", j.bridge_tensile_strength, kNonNegative);
  j.bridge_cohesion = t.number("bridge_cohesion", j.bridge_cohesion, kNonNegative);
  j.bridge_friction_angle = t.number("bridge_friction_angle", j.bridge_friction_angle, kAngle);
  j.point_contact_area_fraction =
      t.number("point_contact_area_fraction", j.point_contact_area_fraction, Range{0.0, 1.0, true, false});
  j.sphere_model = t.choice("sphere_model", j.sphere_model, {"linear", "hertz_mindlin"});
  j.young_modulus = t.number("young_modulus", j.young_modulus, kPositive);
  j.poisson_ratio = t.number("poisson_ratio", j.poisson_ratio, Range::open(-1.0, 0.5));
  j.shear_stiffness_ratio = t.number("shear_stiffness_ratio", j.shear_stiffness_ratio, kPositive);
  j.restitution = t.number("restitution", j.restitution, Range{0.0, 1.0, true, false});
  // Cross-key rules (residual <= peak, ...) are checked by the law builders; report them at this table.
  try {
    (void)joints::make_joint_law(j);
    (void)joints::make_bridge_law(j);
  } catch (const InputError& e) {
    std::string key = e.key();
    if (key.rfind("joint.", 0) == 0) key = key.substr(6);
    throw t.error(key.empty() ? "model" : key, e.what());
  }
}

/// A symmetric 3 x 3 stress tensor [Pa] at `key`.
Mat3 stress_tensor(CaseTable& t, const std::string& key) {
  const std::vector<Vec3> rows = t.vec3s(key, 3);
  if (rows.size() != 3)
    throw t.error(key, "expected a 3 x 3 stress tensor [[sxx,sxy,sxz],[syx,syy,syz],[szx,szy,szz]] [Pa]");
  Mat3 S;
  for (int r = 0; r < 3; ++r) S.row(r) = rows[static_cast<std::size_t>(r)].transpose();
  if (!S.allFinite()) throw t.error(key, "stress components must be finite [Pa]");
  // Symmetry within 1e-9 of the largest component (rounding in a hand-written tensor is not an error).
  if ((S - S.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, S.cwiseAbs().maxCoeff()))
    throw t.error(key, "the stress tensor must be symmetric (sxy = syx, sxz = szx, syz = szy)");
  return 0.5 * (S + S.transpose());
}

/// A face of the intact volume named at `key`.
blocks::DomainSurface surface_key(CaseTable& t, const std::string& key) {
  const std::string name = t.string(key);
  const std::optional<blocks::DomainSurface> s = blocks::parse_surface(name);
  if (!s)
    throw t.error(key,
                  "unknown face '" + name +
                      "': expected base, top, west, east, south, north, slope_face, upper_face, toe, excavation "
                      "or surface");
  return *s;
}

void read_boundary_conditions(CaseTable& t, engine::BoundaryConditionSettings& bc) {
  const std::vector<std::string> rules = {"free", "fixed", "roller", "loaded"};
  const auto rule_of = [&](const std::string& key) -> std::optional<engine::FaceRule> {
    if (!t.has(key)) return std::nullopt;
    const std::string r = t.choice(key, "free", rules);
    return static_cast<engine::FaceRule>(std::find(rules.begin(), rules.end(), r) - rules.begin());
  };
  // `sides` sets the four sides; a side given by name wins over it.
  if (const auto r = rule_of("sides"))
    for (blocks::DomainSurface s : {blocks::DomainSurface::West, blocks::DomainSurface::East,
                                    blocks::DomainSurface::South, blocks::DomainSurface::North}) {
      bc.rule[static_cast<std::size_t>(s)] = *r;
      bc.given[static_cast<std::size_t>(s)] = true;
    }
  for (int k = 0; k < blocks::kDomainSurfaceCount; ++k)
    if (const auto r = rule_of(blocks::surface_name(static_cast<blocks::DomainSurface>(k)))) {
      bc.rule[static_cast<std::size_t>(k)] = *r;
      bc.given[static_cast<std::size_t>(k)] = true;
    }
  std::vector<CaseTable> blocks = t.tables("blocks");
  for (CaseTable& b : blocks) {
    engine::BlockRuleSettings r;
    r.key = b.path();
    for (double x : b.numbers("ids", 0)) {
      if (x != std::floor(x) || x < 0 || x > 1e9) throw b.error("ids", "expected block indices (integers >= 0)");
      r.ids.push_back(static_cast<int>(x));
    }
    if (b.has("region_min") != b.has("region_max"))
      throw b.error(b.has("region_min") ? "region_max" : "region_min",
                    "a region needs both region_min and region_max [x, y, z] [m]");
    if (b.has("region_min")) {
      r.region_min = b.vec3("region_min");
      r.region_max = b.vec3("region_max");
      if (!(r.region_max->array() >= r.region_min->array()).all())
        throw b.error("region_max", "expected region_max >= region_min in x, y and z");
    }
    if (r.ids.empty() && !r.region_min)
      throw b.error("ids", "a block rule needs `ids = [...]` or `region_min` and `region_max`");
    r.fixed = b.choice("rule", "fixed", {"fixed", "free"}) == "fixed";
    b.finish();
    bc.blocks.push_back(std::move(r));
  }
}

engine::BoundarySettings read_boundary(CaseTable& t) {
  engine::BoundarySettings b;
  if (t.has("surface") && t.has("plane"))
    throw t.error("surface", "a [[boundary]] chooses its faces by `surface` or by `plane`, not both");
  if (t.has("surface")) {
    b.surface = surface_key(t, "surface");
    b.file = t.file();
    b.line = t.line();
    b.key = t.path() + ".surface";
  }
  std::optional<CaseTable> plane = b.surface ? std::nullopt : t.table("plane");
  if (!plane && !b.surface)
    throw t.error("plane",
                  "a [[boundary]] needs `plane = { point = [x, y, z], normal = [nx, ny, nz] }` or `surface = \"top\"` "
                  "(a face of the intact volume)");
  if (plane) {
    b.point = plane->vec3("point");
    b.normal = plane->vec3("normal");
    if (!(b.normal.norm() > 0) || !b.normal.allFinite())
      throw plane->error("normal", "expected a non-zero outward normal [nx, ny, nz]");
    b.normal.normalize();
    b.tolerance = plane->number("tolerance", b.tolerance, kPositive);
    b.file = plane->file();
    b.line = plane->line();
    b.key = plane->path();
    plane->finish();
  }
  const int given = int(t.has("traction")) + int(t.has("pressure")) + int(t.has("stress"));
  if (given != 1)
    throw t.error(t.has("traction")       ? "traction"
                      : t.has("pressure") ? "pressure"
                                          : "stress",
                  "a [[boundary]] needs exactly one of `traction = [tx, ty, tz]`, `pressure = p` or `stress = [[...], "
                  "[...], [...]]` [Pa]");
  if (t.has("traction")) {
    b.kind = engine::BoundaryLoadKind::Traction;
    b.traction = t.vec3("traction");
    if (!b.traction.allFinite()) throw t.error("traction", "expected a finite traction vector [Pa]");
  } else if (t.has("pressure")) {
    b.kind = engine::BoundaryLoadKind::Pressure;
    b.pressure = t.number("pressure");
    if (!std::isfinite(b.pressure)) throw t.error("pressure", "expected a finite pressure [Pa]");
  } else {
    b.kind = engine::BoundaryLoadKind::Stress;
    b.stress = stress_tensor(t, "stress");
  }
  return b;
}

void read_mechanics(CaseTable& t, engine::MechanicsSettings& m) {
  m.gravity = t.vec3("gravity", m.gravity);
  const std::string mode = t.choice("mode", "relax", {"relax", "dynamic"});
  m.mode = mode == "relax" ? engine::RunMode::Relax : engine::RunMode::Dynamic;
  m.time = t.number("time", m.time, kPositive);
  if (m.mode == engine::RunMode::Dynamic && !t.has("time"))
    throw t.error("mode", "mode = \"dynamic\" needs `time` (the duration to simulate) [s]");
  const std::string damping = t.choice("damping", "local", {"local", "combined", "none"});
  m.damping = damping == "local" ? engine::DampingKind::Local
      : damping == "combined"    ? engine::DampingKind::Combined
                                 : engine::DampingKind::None;
  // Statics converge fastest with 0.8; a dynamic run is undamped unless asked.
  m.local_damping = t.number("local_damping", m.mode == engine::RunMode::Relax ? 0.8 : 0.0, Range::half_open(0.0, 1.0));
  m.contact_damping = t.number("contact_damping", m.contact_damping, Range::closed(0.0, 1.0));
  if (t.has("dt")) m.dt = t.number("dt", kPositive);
  m.dt_safety = t.number("dt_safety", m.dt_safety, Range{0.0, 1.0, true, false});
  m.density_scaling = t.boolean("density_scaling", m.density_scaling);
  if (m.density_scaling && m.mode == engine::RunMode::Dynamic)
    throw t.error("density_scaling", "density scaling changes the inertia and is allowed only with mode = \"relax\"");
  m.max_steps = t.integer("max_steps", m.max_steps, 1, 1000000000000LL);
  m.ratio_max = t.number("ratio_max", m.ratio_max, kPositive);
  m.ratio_mean = t.number("ratio_mean", m.ratio_mean, kPositive);
  m.history_interval = t.integer("history_interval", m.history_interval, 1, 1000000000LL);
  m.moving_velocity = t.number("moving_velocity", m.moving_velocity, kPositive);
  m.geometry_update_distance = t.number("geometry_update_distance", m.geometry_update_distance, kNonNegative);
  m.normal_margin_tolerance = t.number("normal_margin_tolerance", m.normal_margin_tolerance, Range::closed(0.0, 1e-2));
  if (t.has("initial_stress")) m.initial_stress = stress_tensor(t, "initial_stress");
  m.snapshot_interval = t.integer("snapshot_interval", m.snapshot_interval, 0, 1000000000LL);
  if (t.has("initialisation")) {
    const std::string i = t.choice("initialisation", "none", {"none", "elastic_first", "gravity_ramp"});
    m.initialisation = i == "none" ? engine::Initialisation::None
        : i == "elastic_first"     ? engine::Initialisation::ElasticFirst
                                   : engine::Initialisation::GravityRamp;
    if (m.initialisation == engine::Initialisation::ElasticFirst && m.mode == engine::RunMode::Dynamic)
      throw t.error("initialisation",
                    "\"elastic_first\" starts a relaxation; a dynamic run starts with \"none\" or \"gravity_ramp\"");
  }
  m.ramp_steps = t.integer("ramp_steps", m.ramp_steps, 1, 1000000000LL);
  m.elastic_max_steps = t.integer("elastic_max_steps", m.elastic_max_steps, 1, 1000000000000LL);
  m.mass_scaling = t.choice("mass_scaling", "none", {"none", "added_mass"}) == "none" ? engine::MassScaling::None
                                                                                      : engine::MassScaling::AddedMass;
  if (m.mass_scaling == engine::MassScaling::AddedMass && m.mode != engine::RunMode::Dynamic)
    throw t.error("mass_scaling",
                  "mass scaling is for dynamic runs; a relaxation uses `density_scaling = true` (inertia only)");
  m.mass_scaling_limit = t.number("mass_scaling_limit", m.mass_scaling_limit, Range{0.0, 10.0, true, false});
  m.step_motion_limit = t.number("step_motion_limit", m.step_motion_limit, Range::closed(0.0, 10.0));
  m.penetration_limit = t.number("penetration_limit", m.penetration_limit, Range{0.0, 10.0, true, false});
  m.initial_overlap_limit = t.number("initial_overlap_limit", m.initial_overlap_limit, Range{0.0, 10.0, true, false});
  m.simd_lanes = static_cast<int>(t.integer("simd_lanes", m.simd_lanes, 0, 8));
  if (!simd::valid_lanes(m.simd_lanes))
    throw t.error(
        "simd_lanes",
        "expected 0 (the widest the CPU runs), 1 (the scalar path), 4 or 8, got " + std::to_string(m.simd_lanes));
}

void read_contact(CaseTable& t, contact::ContactSettings& c) {
  // choice() rejects an unknown word with the allowed list; the parsers then cannot fail.
  const std::string method = t.choice("method", contact::to_string(c.narrow.method), {"common_plane", "gjk", "exact"});
  const std::string fallback = t.choice("fallback", contact::to_string(c.narrow.fallback), {"common_plane", "none"});
  const std::string broad =
      t.choice("broad_phase", contact::to_string(c.broad.kind), {"cell_grid", "aabb_tree", "brute_force"});
  if (!contact::parse_method(method, c.narrow.method)) throw t.error("method", "unknown method '" + method + "'");
  if (!contact::parse_fallback(fallback, c.narrow.fallback))
    throw t.error("fallback", "unknown fallback '" + fallback + "'");
  if (!contact::parse_broad_phase(broad, c.broad.kind))
    throw t.error("broad_phase", "unknown broad phase '" + broad + "'");
  const double range = t.number("interaction_range", c.narrow.interaction_range, kNonNegative);
  if (!std::isfinite(range)) throw t.error("interaction_range", "expected a finite distance >= 0 [m]");
  c.narrow.interaction_range = range;
  c.broad.interaction_range = range;
  c.narrow.face_angle_tolerance =
      t.number("face_angle_tolerance", c.narrow.face_angle_tolerance, Range::closed(0.0, 10.0));
  c.broad.skin = t.number("skin", c.broad.skin, kNonNegative);
  if (!std::isfinite(c.broad.skin)) throw t.error("skin", "expected a finite distance >= 0 [m]");
}

engine::BlockSettings read_block(CaseTable& t, int index) {
  engine::BlockSettings b;
  b.name = t.string("name", "");
  const std::string shape = t.choice("shape", "box", {"box", "prism", "polyhedron"});
  b.shape = shape == "box" ? engine::BlockShape::Box
      : shape == "prism"   ? engine::BlockShape::Prism
                           : engine::BlockShape::Polyhedron;
  if (b.shape == engine::BlockShape::Box) {
    b.size = t.vec3("size");
    if (!(b.size.minCoeff() > 0)) throw t.error("size", "expected three edge lengths > 0 [m]");
  } else {
    b.vertices = t.vec3s("vertices", b.shape == engine::BlockShape::Prism ? 3 : 4);
    if (b.shape == engine::BlockShape::Prism) b.height = t.number("height", kPositive);
  }
  b.position = t.vec3("position");
  b.rotation = t.vec3("rotation", b.rotation);
  b.fixed = t.boolean("fixed", false);
  if (t.has("density")) b.density = t.number("density", kPositive);
  b.velocity = t.vec3("velocity", b.velocity);
  b.angular_velocity = t.vec3("angular_velocity", b.angular_velocity);
  b.force = t.vec3("force", b.force);
  // Build the shape now so that degenerate geometry is reported at this table.
  try {
    (void)engine::block_shape(b, index);
  } catch (const InputError& e) {
    throw t.error(b.shape == engine::BlockShape::Box ? "size" : "vertices", e.what());
  }
  return b;
}

}  // namespace

void read_mechanics_sections(CaseTable& root, std::vector<CaseTable>& joint_sets, Case& c) {
  (void)joint_sets;  // their strength overrides are read with their geometry (io/read_blocks.cpp)
  if (auto t = root.table("joint")) {
    read_joint(*t, c.joint);
    t->finish();
  }
  if (auto t = root.table("contact")) {
    read_contact(*t, c.contact);
    t->finish();
  }
  if (auto t = root.table("rock")) {
    c.rock.density = t->number("density", c.rock.density, kPositive);
    t->finish();
  }
  if (auto t = root.table("mechanics")) {
    read_mechanics(*t, c.mechanics);
    t->finish();
  }
  if (auto t = root.table("boundary_conditions")) {
    read_boundary_conditions(*t, c.mechanics.boundary_conditions);
    t->finish();
  }
  std::vector<CaseTable> boundaries = root.tables("boundary");
  for (CaseTable& b : boundaries) {
    c.mechanics.boundaries.push_back(read_boundary(b));
    b.finish();
  }
  // A face named by a [[boundary]] is loaded; one declared loaded needs such an entry; a fixed face takes no load.
  engine::BoundaryConditionSettings& bc = c.mechanics.boundary_conditions;
  std::array<bool, blocks::kDomainSurfaceCount> named{};
  for (std::size_t k = 0; k < boundaries.size(); ++k) {
    const std::optional<blocks::DomainSurface> s = c.mechanics.boundaries[k].surface;
    if (!s) continue;
    const std::size_t i = static_cast<std::size_t>(*s);
    named[i] = true;
    if (bc.rule[i] == engine::FaceRule::Fixed || bc.rule[i] == engine::FaceRule::Roller)
      throw boundaries[k].error("surface",
                                std::string("the face '") + blocks::surface_name(*s) + "' is " +
                                    engine::face_rule_name(bc.rule[i]) + (bc.given[i] ? "" : " by default") +
                                    ": a load on it would do nothing; set boundary_conditions." +
                                    blocks::surface_name(*s) + " = \"loaded\"");
    bc.rule[i] = engine::FaceRule::Loaded;
  }
  if (auto t = root.table("boundary_conditions"))
    for (int k = 0; k < blocks::kDomainSurfaceCount; ++k)
      if (bc.rule[static_cast<std::size_t>(k)] == engine::FaceRule::Loaded && !named[static_cast<std::size_t>(k)]) {
        const char* name = blocks::surface_name(static_cast<blocks::DomainSurface>(k));
        throw t->error(name,
                       std::string("a loaded face needs a [[boundary]] with surface = \"") + name +
                           "\" and its traction, pressure or stress");
      }
  std::vector<CaseTable> blocks = root.tables("block");
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    c.mechanics.blocks.push_back(read_block(blocks[i], static_cast<int>(i)));
    blocks[i].finish();
  }
}

}  // namespace talus::io
