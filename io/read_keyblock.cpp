// Reader for [keyblock] (docs/cases/keyblock.md). The joints (orientation, strength) are read by the
// blocks and mechanics readers from [[joint_set]] and [joint]; this reader only checks that the joint
// sets it names exist.
#include <cmath>

#include "core/orientation.hpp"
#include "io/read_sections.hpp"
#include "keyblock/maximum_blocks.hpp"

namespace talus::io {

namespace {

int joint_set_index(CaseTable& t, const std::string& key, double x, std::size_t sets) {
  if (x != std::floor(x) || x < 0)
    throw t.error(key, "expected a joint-set index (0, 1, ...), got " + std::to_string(x));
  if (x >= double(sets))
    throw t.error(key,
                  "joint set " + std::to_string(int(x)) + " does not exist: the case has " + std::to_string(sets) +
                      " [[joint_set]] table(s), numbered from 0");
  return int(x);
}

void read_slope(CaseTable& t, keyblock::SlopeSettings& s, std::size_t sets) {
  s.face_dip = t.number("face_dip", Range::open(0.0, 90.0));
  s.face_dip_direction = t.number("face_dip_direction", Range::half_open(0.0, 360.0));
  s.upper_dip = t.number("upper_dip", 0.0, Range::half_open(0.0, 90.0));
  s.upper_dip_direction = t.number("upper_dip_direction", s.face_dip_direction, Range::half_open(0.0, 360.0));
  if (t.has("height") == t.has("height_plane1"))
    throw t.error("height",
                  "expected the slope height: `height` (toe to crest on the face's dip line) or "
                  "`height_plane1` (Hoek & Bray's H1, toe to crest along plane 1), one of them");
  if (t.has("height_plane1")) {
    s.height_plane1 = t.number("height_plane1", Range::positive());
    s.height = *s.height_plane1;  // for the crest check below; analyze_slope converts it
  } else {
    s.height = t.number("height", Range::positive());
  }
  {
    // The toe must lie below the upper face through the crest (a convex crest): n_u . (toe - crest) < 0.
    const Vec3 nu = normal_from_dip(s.upper_dip, s.upper_dip_direction);
    const double a = deg2rad(s.face_dip_direction);
    const Vec3 crest =
        s.height * Vec3::UnitZ() - s.height / std::tan(deg2rad(s.face_dip)) * Vec3(std::sin(a), std::cos(a), 0.0);
    if (nu.dot(-crest) >= -1e-9 * s.height)
      throw t.error("upper_dip",
                    "expected an upper face that stays above the toe (a convex crest): it is as steep as the slope "
                    "face or steeper in the face's direction");
  }
  s.max_trace_length = t.number("max_trace_length", 0.0, Range::non_negative());
  s.width = t.number("width", 1.0, Range::positive());
  s.joint_sets.clear();
  if (t.has("joint_sets")) {
    const std::vector<double> js = t.numbers("joint_sets", 1);
    if (js.size() > 2)
      throw t.error("joint_sets",
                    "expected one (planar slide) or two (wedge) joint-set indices, got " + std::to_string(js.size()));
    for (double x : js) s.joint_sets.push_back(joint_set_index(t, "joint_sets", x, sets));
    if (s.joint_sets.size() == 2 && s.joint_sets[0] == s.joint_sets[1])
      throw t.error("joint_sets", "expected two different joint sets");
  } else {
    if (sets < 2)
      throw t.error(
          "joint_sets",
          "a wedge needs two [[joint_set]] tables (or give joint_sets = [i] for a planar slide); the case has " +
              std::to_string(sets));
    s.joint_sets = {0, 1};
  }
  s.basal_joint_set = -1;
  if (t.has("basal_joint_set")) {
    s.basal_joint_set = joint_set_index(t, "basal_joint_set", t.number("basal_joint_set"), sets);
    if (s.joint_sets.size() != 2)
      throw t.error("basal_joint_set", "a basal plane needs a two-plane wedge (joint_sets = [i, j])");
    for (int j : s.joint_sets)
      if (j == s.basal_joint_set) throw t.error("basal_joint_set", "expected a joint set other than the wedge planes");
  }
  if (auto c = t.table("tension_crack")) {
    s.tension_crack = true;
    s.crack_dip = c->number("dip", 90.0, Range{0.0, 90.0, true, false});
    s.crack_dip_direction = c->number("dip_direction", s.face_dip_direction, Range::half_open(0.0, 360.0));
    if (c->has("distance") == c->has("distance_plane1"))
      throw c->error("distance",
                     "expected the crack's position: `distance` (horizontal, behind the crest on the "
                     "face's dip line) or `distance_plane1` (Hoek & Bray's L, along plane 1's trace), one "
                     "of them");
    if (c->has("distance_plane1")) s.crack_distance_plane1 = c->number("distance_plane1", Range::non_negative());
    else s.crack_distance = c->number("distance", Range::non_negative());
    c->finish();
  }
  t.finish();
}

std::vector<std::array<double, 2>> read_section(CaseTable& t) {
  const std::string shape = t.choice("shape", "polygon", {"polygon", "circle", "rectangle"});
  std::vector<std::array<double, 2>> s;
  if (shape == "circle") {
    const double r = t.number("radius", Range::positive());
    const std::int64_t n = t.integer("segments", 48, 8, 720);
    for (std::int64_t k = 0; k < n; ++k) {
      const double a = 2 * kPi * double(k) / double(n);
      s.push_back({r * std::cos(a), r * std::sin(a)});
    }
    return s;
  }
  if (shape == "rectangle") {
    const double w = t.number("width", Range::positive()), h = t.number("height", Range::positive());
    return {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
  }
  if (!t.has("section"))
    throw t.error("section",
                  "expected the cross-section vertices [[u, v], ...] (or shape = \"circle\" / \"rectangle\")");
  t.accept("section");
  const TomlValue& v = t.value().as_table().at("section");
  if (!v.is_array()) throw t.error("section", "expected an array of [u, v] pairs");
  for (const TomlValue& p : v.as_array()) {
    if (!p.is_array() || p.as_array().size() != 2) throw t.error("section", "expected each vertex as [u, v]");
    std::array<double, 2> q{};
    for (int k = 0; k < 2; ++k) {
      const TomlValue& x = p.as_array()[k];
      if (x.is_floating()) q[k] = x.as_floating();
      else if (x.is_integer()) q[k] = double(x.as_integer());
      else throw t.error("section", "expected numbers in each [u, v] vertex");
    }
    s.push_back(q);
  }
  return s;
}

void read_tunnel(CaseTable& t, keyblock::TunnelSettings& s) {
  s.trend = t.number("trend", Range::half_open(0.0, 360.0));
  s.plunge = t.number("plunge", 0.0, Range::closed(-90.0, 90.0));
  s.section = read_section(t);
  std::vector<Eigen::Vector2d> sec;
  for (const auto& p : s.section) sec.emplace_back(p[0], p[1]);
  if (const std::string why = keyblock::section_problem(sec); !why.empty())
    throw t.error("section", "expected a convex cross-section: " + why);
  t.finish();
}

void read_water(CaseTable& t, keyblock::WaterSettings& w, std::size_t sets, const keyblock::SlopeSettings* slope) {
  w.model = t.choice("model", "none", {"none", "water_table", "tension_crack", "face_pressure", "saturated_wedge"});
  if (w.model == "saturated_wedge" &&
      (!slope || slope->joint_sets.size() != 2 || slope->tension_crack || slope->basal_joint_set >= 0))
    throw t.error("model",
                  "the saturated_wedge water model (Hoek & Bray) is for a slope wedge of two joint sets without a "
                  "tension crack or basal plane");
  w.unit_weight = t.number("unit_weight", 9810.0, Range::positive());
  if (w.model == "water_table") w.level = t.number("level", Range::any());
  if (w.model == "tension_crack") {
    if (!slope || !slope->tension_crack)
      throw t.error("model", "the tension_crack water model needs a slope with a [keyblock.slope.tension_crack]");
    w.crack_depth = t.number("crack_depth", Range::non_negative());
  }
  if (w.model == "face_pressure") {
    w.face_pressure = t.numbers("face_pressure", 1, Range::non_negative());
    if (w.face_pressure.size() != sets)
      throw t.error("face_pressure",
                    "expected one pressure per [[joint_set]] (" + std::to_string(sets) + "), got " +
                        std::to_string(w.face_pressure.size()));
  }
  t.finish();
}

}  // namespace

void read_keyblock_sections(CaseTable& root, std::vector<CaseTable>& joint_sets, Case& c) {
  (void)joint_sets;  // no keyblock-only [[joint_set]] keys
  std::optional<CaseTable> t = root.table("keyblock");
  if (!t) return;
  keyblock::KeyblockSettings& k = c.keyblock;
  k.present = true;
  const std::size_t sets = c.model.joint_sets.size();
  k.mode = t->choice("mode", "slope", {"slope", "tunnel"});
  if (t->has("unit_weight")) k.unit_weight = t->number("unit_weight", Range::positive());
  k.seismic_coefficient = t->number("seismic_coefficient", 0.0, Range::closed(0.0, 1.0));
  if (t->has("seismic_trend")) k.seismic_trend = t->number("seismic_trend", Range::half_open(0.0, 360.0));
  k.seismic_plunge = t->number("seismic_plunge", 0.0, Range::closed(-90.0, 90.0));
  if (k.mode == "slope") {
    std::optional<CaseTable> s = t->table("slope");
    if (!s)
      throw t->error("slope", "mode = \"slope\" needs a [keyblock.slope] table (face_dip, face_dip_direction, height)");
    read_slope(*s, k.slope, sets);
  } else {
    std::optional<CaseTable> s = t->table("tunnel");
    if (!s) throw t->error("tunnel", "mode = \"tunnel\" needs a [keyblock.tunnel] table (trend, section)");
    if (sets < 3)
      throw s->error("trend",
                     "tunnel analysis needs at least three [[joint_set]] tables; the case has " + std::to_string(sets));
    read_tunnel(*s, k.tunnel);
    if (k.seismic_coefficient > 0 && !k.seismic_trend)
      throw t->error("seismic_trend",
                     "expected the direction of the seismic force (trend) when seismic_coefficient > 0 in a tunnel");
  }
  if (sets > 12)
    throw t->error("mode",
                   "block theory enumerates 2^n pyramids: at most 12 joint sets, the case has " + std::to_string(sets));
  if (auto w = t->table("water")) read_water(*w, k.water, sets, k.mode == "slope" ? &k.slope : nullptr);
  for (CaseTable& b : t->tables("bolt")) {
    keyblock::BoltSettings bs;
    bs.trend = b.number("trend", 0.0, Range::half_open(0.0, 360.0));
    bs.plunge = b.number("plunge", -90.0, Range::closed(-90.0, 90.0));
    bs.capacity = b.number("capacity", Range::non_negative());
    bs.surface =
        b.choice("surface", "", {"", "slope", "roof", "floor", "left_wall", "right_wall", "end_ahead", "end_behind"});
    bs.passive = b.choice("type", "passive", {"passive", "active"}) == "passive";
    b.finish();
    k.bolts.push_back(bs);
  }
  if (auto s = t->table("screen")) {
    k.screen.fs_threshold = s->number("fs_threshold", 1.5, Range::positive());
    if (s->has("free_normals")) {
      k.screen.free_normals = s->vec3s("free_normals");
      for (const Vec3& n : k.screen.free_normals)
        if (!(n.norm() > 0)) throw s->error("free_normals", "expected non-zero normal vectors");
    }
    s->finish();
  }
  t->finish();
}

}  // namespace talus::io
