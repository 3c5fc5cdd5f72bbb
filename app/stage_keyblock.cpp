// The "keyblock" stage: Goodman-Shi block theory on the case's joint sets and free surfaces, the
// maximum key blocks, and (when an earlier stage left a cut model) the finite-block screen.
// Summary keys: docs/summary/keyblock.md.
#include <cmath>

#include "app/stage.hpp"
#include "core/orientation.hpp"
#include "keyblock/maximum_blocks.hpp"
#include "keyblock/screen.hpp"

namespace talus::app {

namespace {

using nlohmann::json;

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
/// A factor of safety: a number, or null when infinite (stable: the force presses the block in).
json fs_value(double fs) { return std::isfinite(fs) ? json(fs) : json(nullptr); }

json sliding_planes(const keyblock::Equilibrium& e, const std::vector<keyblock::JointPlane>& planes) {
  json a = json::array();
  for (int k : e.sliding_faces) a.push_back(k >= 0 && k < int(planes.size()) ? planes[k].joint_set : -1);
  return a;
}

json direction(const keyblock::Equilibrium& e) { return e.direction.norm() > 0 ? vec(e.direction) : json(nullptr); }

keyblock::Loads make_loads(const io::Case& c, const keyblock::KeyblockSettings& k) {
  keyblock::Loads l;
  const double g = c.mechanics.gravity.norm();
  if (k.unit_weight) {
    l.unit_weight = *k.unit_weight;
  } else {
    if (!(g > 0))
      throw InputError(c.file, 0, "keyblock.unit_weight", "expected unit_weight when [mechanics] gravity is zero");
    l.unit_weight = c.rock.density * g;
  }
  if (g > 0) l.down = c.mechanics.gravity / g;
  l.seismic_coefficient = k.seismic_coefficient;
  const double trend = k.seismic_trend ? *k.seismic_trend : k.slope.face_dip_direction;
  l.seismic_direction = line_from_trend_plunge(trend, k.seismic_plunge);
  for (const keyblock::BoltSettings& b : k.bolts)
    l.bolts.push_back({line_from_trend_plunge(b.trend, b.plunge), b.capacity, b.surface, b.passive});
  const keyblock::WaterSettings& w = k.water;
  l.water.unit_weight = w.unit_weight;
  l.water.level = w.level;
  l.water.crack_depth = w.crack_depth;
  if (w.model == "water_table") l.water.model = keyblock::WaterModel::WaterTable;
  if (w.model == "tension_crack") l.water.model = keyblock::WaterModel::TensionCrack;
  if (w.model == "face_pressure") l.water.model = keyblock::WaterModel::FacePressure;
  if (w.model == "saturated_wedge") l.water.model = keyblock::WaterModel::SaturatedWedge;
  return l;
}

}  // namespace

void run_keyblock(RunContext& ctx) {
  const io::Case& c = ctx.kase;
  const keyblock::KeyblockSettings& k = c.keyblock;
  if (!k.present) throw InputError(c.file, 0, "keyblock", "stage 'keyblock' needs a [keyblock] section");

  // One plane per joint set, strength from the set or from [joint].
  std::vector<keyblock::JointPlane> all;
  for (std::size_t i = 0; i < c.model.joint_sets.size(); ++i) {
    const blocks::JointSetSettings& js = c.model.joint_sets[i];
    keyblock::JointPlane p;
    p.normal = normal_from_dip(js.dip, js.dip_direction);
    p.friction_angle = js.strength.friction_angle.value_or(c.joint.friction_angle);
    p.cohesion = js.strength.cohesion.value_or(c.joint.cohesion);
    p.joint_set = int(i);
    all.push_back(p);
  }
  keyblock::Loads loads = make_loads(c, k);
  std::vector<double> pressure_by_set = k.water.face_pressure;

  keyblock::Analysis a;
  json converted;  // slope geometry from Hoek & Bray's inputs, when given
  ctx.progress.begin("keyblock", 0);
  try {
    if (k.mode == "slope") {
      keyblock::SlopeGeometry g;
      g.face_dip = k.slope.face_dip;
      g.face_dip_direction = k.slope.face_dip_direction;
      g.upper_dip = k.slope.upper_dip;
      g.upper_dip_direction = k.slope.upper_dip_direction;
      g.height = k.slope.height;
      g.max_trace_length = k.slope.max_trace_length;
      g.planes = k.slope.joint_sets;
      g.basal_plane = k.slope.basal_joint_set;
      g.tension_crack = k.slope.tension_crack;
      g.crack_dip = k.slope.crack_dip;
      g.crack_dip_direction = k.slope.crack_dip_direction;
      g.crack_distance = k.slope.crack_distance;
      g.width = k.slope.width;
      g.plane1_height = k.slope.height_plane1;
      g.crack_distance_plane1 = k.slope.crack_distance_plane1;
      // Face pressures follow the analysed planes (wedge planes, then the basal plane).
      std::vector<int> idx = g.planes;
      if (g.basal_plane >= 0) idx.push_back(g.basal_plane);
      loads.water.face_pressure.clear();
      for (int i : idx) loads.water.face_pressure.push_back(i < int(pressure_by_set.size()) ? pressure_by_set[i] : 0.0);
      a = keyblock::analyze_slope(all, g, loads);
      if (g.plane1_height || g.crack_distance_plane1) {
        // Hoek & Bray's inputs as the analysis used them (docs/keyblock.md, "Hoek & Bray's wedge inputs").
        const keyblock::SlopeGeometry used = keyblock::with_hoek_bray_inputs(all, g);
        converted = json{{"height", used.height}};
        if (g.tension_crack) converted["crack_distance"] = used.crack_distance;
      }
    } else {
      keyblock::TunnelGeometry t;
      t.trend = k.tunnel.trend;
      t.plunge = k.tunnel.plunge;
      for (const auto& p : k.tunnel.section) t.section.emplace_back(p[0], p[1]);
      loads.water.face_pressure = pressure_by_set;
      a = keyblock::analyze_tunnel(all, t, loads);
    }
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(c.file, 0, e.key().empty() ? "keyblock" : e.key(), e.what());
  }

  json out;
  out["mode"] = k.mode;
  json planes = json::array();
  for (const keyblock::JointPlane& p : a.planes) {
    // The dip and dip direction as the case gives them (a normal turned back into angles rounds them).
    double dip = 0, dd = 0;
    dip_from_normal(p.normal, dip, dd);
    if (p.joint_set >= 0 && p.joint_set < int(c.model.joint_sets.size())) {
      dip = c.model.joint_sets[static_cast<std::size_t>(p.joint_set)].dip;
      dd = c.model.joint_sets[static_cast<std::size_t>(p.joint_set)].dip_direction;
    }
    planes.push_back({{"joint_set", p.joint_set},
                      {"dip", dip},
                      {"dip_direction", dd},
                      {"friction_angle", p.friction_angle},
                      {"cohesion", p.cohesion}});
  }
  out["planes"] = planes;
  if (!converted.is_null()) out["slope_geometry"] = converted;
  json pyramids = json::object();
  for (const keyblock::SurfacePyramids& s : a.surfaces) {
    json arr = json::array();
    for (const keyblock::Pyramid& p : s.pyramids)
      arr.push_back({{"code", p.code},
                     {"empty", p.empty},
                     {"finite", p.finite},
                     {"removable", p.removable},
                     {"mode", keyblock::mode_name(p.equilibrium.mode)},
                     {"sliding_planes", sliding_planes(p.equilibrium, a.planes)},
                     {"sliding_direction", direction(p.equilibrium)},
                     {"fs", p.removable ? fs_value(p.equilibrium.fs) : json(nullptr)}});
    pyramids[s.surface.name] = arr;
  }
  out["pyramids"] = pyramids;
  json blocks = json::array();
  for (const keyblock::KeyBlock& b : a.blocks) {
    const keyblock::Equilibrium& e = b.loads.equilibrium;
    json areas = json::array(), water = json::array(), reactions = json::array();
    for (double x : b.loads.joint_area) areas.push_back(x);
    for (double x : b.loads.water_force) water.push_back(x);
    for (double x : e.normal_reaction) reactions.push_back(x);
    blocks.push_back({{"free_surface", b.free_surface},
                      {"code", b.code},
                      {"volume", b.volume},
                      {"weight", b.loads.weight},
                      {"mode", keyblock::mode_name(e.mode)},
                      {"sliding_planes", sliding_planes(e, a.planes)},
                      {"sliding_direction", direction(e)},
                      {"fs", fs_value(e.fs)},
                      {"normal_reactions", reactions},
                      {"joint_areas", areas},
                      {"water_forces", water},
                      {"crack_water_force", b.loads.crack_water_force},
                      {"active_force", vec(b.loads.active)},
                      {"passive_force", vec(b.loads.passive)},
                      {"toppling", e.toppling},
                      {"fs_toppling", std::isnan(e.fs_toppling) ? json(nullptr) : fs_value(e.fs_toppling)}});
  }
  out["blocks"] = blocks;

  if (ctx.model) {
    keyblock::ScreenSettings ss;
    ss.fs_threshold = k.screen.fs_threshold;
    ss.free_normals = k.screen.free_normals;
    if (k.mode == "slope") {
      ss.free_normals.push_back(normal_from_dip(k.slope.face_dip, k.slope.face_dip_direction));
      ss.free_normals.push_back(normal_from_dip(k.slope.upper_dip, k.slope.upper_dip_direction));
    }
    keyblock::JointPlane def;
    def.friction_angle = c.joint.friction_angle;
    def.cohesion = c.joint.cohesion;
    keyblock::Loads sl = loads;
    sl.water.face_pressure = pressure_by_set;
    const keyblock::Screen s = keyblock::screen_blocks(*ctx.model, all, def, sl, ss);
    ctx.keyblock_flagged = s.dynamic_check;
    json exposed = json::array();
    for (const keyblock::ScreenedBlock& b : s.exposed)
      exposed.push_back({{"block", b.block},
                         {"volume", b.volume},
                         {"weight", b.weight},
                         {"free_faces", b.free_faces},
                         {"contact_faces", b.contact_faces},
                         {"removable", b.removable},
                         {"mode", keyblock::mode_name(b.equilibrium.mode)},
                         {"sliding_direction", direction(b.equilibrium)},
                         {"fs", b.removable ? fs_value(b.equilibrium.fs) : json(nullptr)},
                         {"toppling", b.equilibrium.toppling},
                         {"fs_toppling",
                          std::isnan(b.equilibrium.fs_toppling) || !b.removable ? json(nullptr)
                                                                                : fs_value(b.equilibrium.fs_toppling)},
                         {"needs_dynamic_check", b.needs_dynamic_check}});
    out["screen"] = {{"blocks_total", ctx.model->blocks.size()},
                     {"exposed", exposed},
                     {"dynamic_check", s.dynamic_check},
                     {"fs_threshold", ss.fs_threshold}};
  }
  ctx.progress.end();
  ctx.summary["keyblock"] = out;
}

}  // namespace talus::app
