#include "io/checkpoint.hpp"

#include <bit>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/fields.hpp"
#include "core/version.hpp"
#include "io/hdf5.hpp"

namespace talus::io {

namespace {

std::int64_t as_int(std::uint64_t v) { return std::bit_cast<std::int64_t>(v); }
std::uint64_t as_uint(std::int64_t v) { return std::bit_cast<std::uint64_t>(v); }

// ---- writing ----

void put(const h5::Group& g, const std::string& name, const std::vector<double>& v) { g.write(name, v, {v.size()}); }

void put(const h5::Group& g, const std::string& name, const std::vector<std::int64_t>& v) {
  g.write(name, v, {v.size()});
}

template <class Alloc>
void put(const h5::Group& g, const std::string& name, const std::vector<Vec3, Alloc>& v) {
  std::vector<double> d;
  d.reserve(3 * v.size());
  for (const Vec3& x : v) d.insert(d.end(), {x.x(), x.y(), x.z()});
  g.write(name, d, {v.size(), 3});
}

void put(const h5::Group& g, const std::string& name, const std::vector<Quat>& v) {
  std::vector<double> d;
  d.reserve(4 * v.size());
  for (const Quat& q : v) d.insert(d.end(), {q.w(), q.x(), q.y(), q.z()});
  g.write(name, d, {v.size(), 4});
}

template <class T, class Alloc>
void put_ints(const h5::Group& g, const std::string& name, const std::vector<T, Alloc>& v) {
  std::vector<std::int64_t> d(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) d[i] = static_cast<std::int64_t>(v[i]);
  put(g, name, d);
}

// ---- reading (every shape is checked; HDF5 errors become std::runtime_error naming the object) ----

[[noreturn]] void bad(const h5::Group& g, const std::string& name, const std::string& what) {
  throw std::runtime_error(g.where() + "/" + name + ": " + what);
}

std::vector<double> get_doubles(const h5::Group& g, const std::string& name, std::size_t cols = 1) {
  const h5::Dims d = g.dims(name);
  if (cols == 1 ? d.size() != 1 : (d.size() != 2 || d[1] != cols))
    bad(g, name,
        "expected " + std::string(cols == 1 ? "a 1-D dataset" : "a dataset of " + std::to_string(cols) + " columns"));
  return g.read_doubles(name);
}

std::vector<std::int64_t> get_ints(const h5::Group& g, const std::string& name, std::size_t cols = 1) {
  const h5::Dims d = g.dims(name);
  if (cols == 1 ? d.size() != 1 : (d.size() != 2 || d[1] != cols))
    bad(g, name,
        "expected " + std::string(cols == 1 ? "a 1-D dataset" : "a dataset of " + std::to_string(cols) + " columns"));
  return g.read_ints(name);
}

std::vector<Vec3> get_vec3(const h5::Group& g, const std::string& name) {
  const std::vector<double> d = get_doubles(g, name, 3);
  std::vector<Vec3> v(d.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return v;
}

std::vector<Quat> get_quat(const h5::Group& g, const std::string& name) {
  const std::vector<double> d = get_doubles(g, name, 4);
  std::vector<Quat> v(d.size() / 4);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Quat(d[4 * i], d[4 * i + 1], d[4 * i + 2], d[4 * i + 3]);
  return v;
}

template <class T>
std::vector<T> get_as(const h5::Group& g, const std::string& name) {
  const std::vector<std::int64_t> d = get_ints(g, name);
  std::vector<T> out(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) out[i] = static_cast<T>(d[i]);
  return out;
}

template <class T, class Alloc>
void assign(std::vector<T, Alloc>& to, const std::vector<T>& from) {
  to.assign(from.begin(), from.end());
}

// ---- a field-listed array (core/fields.hpp) as one dataset, by element type ----

/// The history records as one dataset per field of joints::kHistoryFields below group `name` (n x count).
template <class Alloc>
void put_array(const h5::Group& g, const std::string& name, const std::vector<joints::ContactHistory, Alloc>& v) {
  const h5::Group h = g.create_group(name);
  for (const joints::HistoryField& f : joints::kHistoryFields) {
    if (f.kind == joints::HistoryField::kPadding) continue;
    std::vector<double> d;
    std::vector<std::int64_t> i;
    for (const joints::ContactHistory& r : v) {
      const auto* base = reinterpret_cast<const unsigned char*>(&r) + f.offset;
      for (std::size_t k = 0; k < f.count; ++k) {
        if (f.kind == joints::HistoryField::kDouble) {
          double x;
          std::memcpy(&x, base + k * sizeof(double), sizeof x);
          d.push_back(x);
        } else {
          std::uint32_t x;
          std::memcpy(&x, base + k * sizeof(x), sizeof x);
          i.push_back(static_cast<std::int64_t>(x));
        }
      }
    }
    const h5::Dims dims = f.count == 1 ? h5::Dims{v.size()} : h5::Dims{v.size(), f.count};
    if (f.kind == joints::HistoryField::kDouble) h.write(f.name, d, dims);
    else h.write(f.name, i, dims);
  }
}

template <class T, class Alloc>
void put_array(const h5::Group& g, const std::string& name, const std::vector<T, Alloc>& v) {
  if constexpr (std::is_same_v<T, Vec3> || std::is_same_v<T, Quat> || std::is_same_v<T, double>) {
    put(g, name, std::vector<T>(v.begin(), v.end()));
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    std::vector<std::int64_t> d(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) d[k] = as_int(v[k]);
    put(g, name, d);
  } else {  // integers and integer enums
    put_ints(g, name, v);
  }
}

template <class Alloc>
void get_array(const h5::Group& g, const std::string& name, std::vector<joints::ContactHistory, Alloc>& v) {
  const h5::Group h = g.open_group(name);
  bool sized = false;
  for (const joints::HistoryField& f : joints::kHistoryFields) {
    if (f.kind == joints::HistoryField::kPadding) continue;
    const std::vector<double> d =
        f.kind == joints::HistoryField::kDouble ? get_doubles(h, f.name, f.count) : std::vector<double>{};
    const std::vector<std::int64_t> i =
        f.kind == joints::HistoryField::kUint32 ? get_ints(h, f.name, f.count) : std::vector<std::int64_t>{};
    const std::size_t n = (f.kind == joints::HistoryField::kDouble ? d.size() : i.size()) / f.count;
    if (!sized) v.assign(n, joints::ContactHistory{}), sized = true;
    if (n != v.size()) bad(h, f.name, "has " + std::to_string(n) + " records, expected " + std::to_string(v.size()));
    for (std::size_t r = 0; r < n; ++r) {
      auto* base = reinterpret_cast<unsigned char*>(&v[r]) + f.offset;
      for (std::size_t k = 0; k < f.count; ++k) {
        if (f.kind == joints::HistoryField::kDouble) {
          std::memcpy(base + k * sizeof(double), &d[r * f.count + k], sizeof(double));
        } else {
          const std::int64_t x = i[r * f.count + k];
          if (x < 0 || x > std::int64_t{0xffffffff}) bad(h, f.name, "value out of range of 32 bits");
          const std::uint32_t u = static_cast<std::uint32_t>(x);
          std::memcpy(base + k * sizeof(u), &u, sizeof u);
        }
      }
    }
  }
}

template <class T, class Alloc>
void get_array(const h5::Group& g, const std::string& name, std::vector<T, Alloc>& v) {
  if constexpr (std::is_same_v<T, Vec3>) {
    assign(v, get_vec3(g, name));
  } else if constexpr (std::is_same_v<T, Quat>) {
    assign(v, get_quat(g, name));
  } else if constexpr (std::is_same_v<T, double>) {
    assign(v, get_doubles(g, name));
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    v.clear();
    for (std::int64_t x : get_ints(g, name)) v.push_back(as_uint(x));
  } else if constexpr (std::is_same_v<T, contact::ContactType>) {
    assign(v, get_as<contact::ContactType>(g, name));
    for (contact::ContactType t : v)
      if (static_cast<int>(t) >= contact::kContactTypeCount) bad(g, name, "unknown contact type");
  } else {
    assign(v, get_as<T>(g, name));
  }
}

/// Every field of a field-listed struct as one dataset named after it.
template <class S>
void put_fields(const h5::Group& g, const S& s) {
  for_each_field(s, [&](const char* name, const auto& array) { put_array(g, name, array); });
}
template <class S>
void get_fields(const h5::Group& g, S& s) {
  for_each_field(s, [&](const char* name, auto& array) { get_array(g, name, array); });
}

constexpr int kEnergyTerms = 10;
std::vector<double> energy_terms(const engine::EnergyLedger& e) {
  return {e.kinetic, e.kinetic_initial, e.elastic, e.elastic_initial, e.gravity,
          e.applied, e.friction,        e.damping, e.contact_work,    e.contact_geometry};
}

constexpr int kHistoryColumns = 10;  // HistoryRecord without `step`

std::vector<std::int64_t> counter_values(const contact::NarrowPhaseCounters& c) {
  std::vector<std::int64_t> v{as_int(c.pairs_tested), as_int(c.contacts), as_int(c.fallbacks), as_int(c.failures)};
  for (std::uint64_t t : c.by_type) v.push_back(as_int(t));
  return v;
}

void write_world(const h5::Group& g, const engine::WorldState& w) {
  put_fields(g, w.bodies);
  put(g, "gravity", std::vector<double>{w.gravity.x(), w.gravity.y(), w.gravity.z()});
  put(g, "energy", energy_terms(w.energy));
  g.set_attribute("damping_kind", static_cast<std::int64_t>(w.damping));
  g.set_attribute("alpha", w.alpha);
  g.set_attribute("time", w.time);
  g.set_attribute("steps", w.steps);
  g.set_attribute("local_dissipation", w.local_dissipation);
  g.set_attribute("energy_floor", w.energy_floor);
  // [[boundary]] face loads: one row per loaded face (datasets absent when there are none).
  if (!w.boundary_loads.empty()) {
    std::vector<std::int64_t> body, face, kind;
    std::vector<Vec3> traction;
    std::vector<double> pressure, stress;
    for (const engine::BoundaryFaceLoad& l : w.boundary_loads) {
      body.push_back(l.body);
      face.push_back(l.face);
      kind.push_back(static_cast<std::int64_t>(l.kind));
      traction.push_back(l.traction);
      pressure.push_back(l.pressure);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) stress.push_back(l.stress(r, c));
    }
    put(g, "boundary_body", body);
    put(g, "boundary_face", face);
    put(g, "boundary_kind", kind);
    put(g, "boundary_traction", traction);
    put(g, "boundary_pressure", pressure);
    g.write("boundary_stress", stress, {w.boundary_loads.size(), 9});
  }
}

engine::WorldState read_world(const h5::Group& g) {
  engine::WorldState w;
  get_fields(g, w.bodies);
  const std::vector<double> gr = get_doubles(g, "gravity");
  if (gr.size() != 3) bad(g, "gravity", "expected 3 values");
  w.gravity = Vec3(gr[0], gr[1], gr[2]);
  const std::vector<double> e = get_doubles(g, "energy");
  if (e.size() != kEnergyTerms) bad(g, "energy", "expected " + std::to_string(kEnergyTerms) + " values");
  w.energy = {e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8], e[9]};
  const std::int64_t kind = g.attribute_int("damping_kind");
  if (kind < 0 || kind > static_cast<std::int64_t>(engine::DampingKind::Combined))
    bad(g, "damping_kind", "unknown damping kind");
  w.damping = static_cast<engine::DampingKind>(kind);
  w.alpha = g.attribute_double("alpha");
  w.time = g.attribute_double("time");
  w.steps = g.attribute_int("steps");
  w.local_dissipation = g.attribute_double("local_dissipation");
  w.energy_floor = g.attribute_double("energy_floor");
  if (g.exists("boundary_body")) {
    const std::vector<std::int64_t> body = get_ints(g, "boundary_body"), face = get_ints(g, "boundary_face"),
                                    kind = get_ints(g, "boundary_kind");
    const std::vector<Vec3> traction = get_vec3(g, "boundary_traction");
    const std::vector<double> pressure = get_doubles(g, "boundary_pressure"),
                              stress = get_doubles(g, "boundary_stress", 9);
    const std::size_t n = body.size();
    if (face.size() != n || kind.size() != n || traction.size() != n || pressure.size() != n || stress.size() != 9 * n)
      bad(g, "boundary_body", "the boundary load datasets differ in length");
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] < 0 || kind[i] > static_cast<std::int64_t>(engine::BoundaryLoadKind::Stress))
        bad(g, "boundary_kind", "unknown boundary load kind");
      engine::BoundaryFaceLoad l;
      l.body = static_cast<BodyId>(body[i]);
      l.face = static_cast<int>(face[i]);
      l.kind = static_cast<engine::BoundaryLoadKind>(kind[i]);
      l.traction = traction[i];
      l.pressure = pressure[i];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) l.stress(r, c) = stress[9 * i + 3 * r + c];
      w.boundary_loads.push_back(l);
    }
  }
  return w;
}

void write_contacts(const h5::Group& g, const engine::ContactModelState& s) {
  put_fields(g, s.current);
  put_fields(g, s.slots);
  put_fields(g, s.detected);
  std::vector<double> bounds;
  for (const blocks::Aabb& b : s.broad_phase_bounds)
    bounds.insert(bounds.end(), {b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z()});
  g.write("broad_phase_bounds", bounds, {s.broad_phase_bounds.size(), 6});
  put(g, "narrow_phase_counters", counter_values(s.counters));
  g.set_attribute("broad_phase_rebuilds", as_int(s.broad_phase_rebuilds));
  g.set_attribute("need_detection", std::int64_t{s.need_detection});
  g.set_attribute("first_evaluation", std::int64_t{s.first_evaluation});
  g.set_attribute("detections", as_int(s.detections));
  g.set_attribute("last_dt", s.last_dt);
  g.set_attribute("elastic", s.elastic);
  g.set_attribute("friction", s.friction);
  g.set_attribute("viscous", s.viscous);
  g.set_attribute("geometry", s.geometry);
}

engine::ContactModelState read_contacts(const h5::Group& g) {
  engine::ContactModelState s;
  get_fields(g, s.current);
  get_fields(g, s.slots);
  get_fields(g, s.detected);
  const std::vector<double> bounds = get_doubles(g, "broad_phase_bounds", 6);
  for (std::size_t k = 0; k + 6 <= bounds.size(); k += 6) {
    blocks::Aabb b;
    b.min = Vec3(bounds[k], bounds[k + 1], bounds[k + 2]);
    b.max = Vec3(bounds[k + 3], bounds[k + 4], bounds[k + 5]);
    s.broad_phase_bounds.push_back(b);
  }
  const std::vector<std::int64_t> counters = get_ints(g, "narrow_phase_counters");
  if (counters.size() != 4 + contact::kContactTypeCount) bad(g, "narrow_phase_counters", "wrong number of counters");
  s.counters.pairs_tested = as_uint(counters[0]);
  s.counters.contacts = as_uint(counters[1]);
  s.counters.fallbacks = as_uint(counters[2]);
  s.counters.failures = as_uint(counters[3]);
  for (int t = 0; t < contact::kContactTypeCount; ++t)
    s.counters.by_type[static_cast<std::size_t>(t)] = as_uint(counters[4 + static_cast<std::size_t>(t)]);
  s.broad_phase_rebuilds = as_uint(g.attribute_int("broad_phase_rebuilds"));
  s.need_detection = g.attribute_int("need_detection") != 0;
  s.first_evaluation = g.attribute_int("first_evaluation") != 0;
  s.detections = as_uint(g.attribute_int("detections"));
  s.last_dt = g.attribute_double("last_dt");
  s.elastic = g.attribute_double("elastic");
  s.friction = g.attribute_double("friction");
  s.viscous = g.attribute_double("viscous");
  s.geometry = g.attribute_double("geometry");
  return s;
}

void write_run(const h5::Group& g, const engine::RunReport& r, std::int64_t next_snapshot) {
  g.set_attribute("steps", r.steps);
  g.set_attribute("time", r.time);
  g.set_attribute("dt", r.dt);
  g.set_attribute("critical_dt", r.critical.dt);
  g.set_attribute("critical_body", std::int64_t{r.critical.body});
  g.set_attribute("critical_rotational", std::int64_t{r.critical.rotational});
  g.set_attribute("next_snapshot", next_snapshot);
  g.set_attribute("elastic_steps", r.elastic_steps);
  g.set_attribute("elastic_converged", std::int64_t{r.elastic_converged});
  std::vector<std::int64_t> step;
  std::vector<double> rows;
  for (const engine::HistoryRecord& h : r.history) {
    step.push_back(h.step);
    rows.insert(rows.end(),
                {h.time, h.ratio_max, h.ratio_mean, h.kinetic, h.elastic, h.gravity, h.friction, h.damping,
                 h.balance_error, h.max_speed});
  }
  put(g, "history_step", step);
  g.write("history", rows, {r.history.size(), kHistoryColumns});
}

engine::RunReport read_run(const h5::Group& g, std::int64_t& next_snapshot) {
  engine::RunReport r;
  r.steps = g.attribute_int("steps");
  r.time = g.attribute_double("time");
  r.dt = g.attribute_double("dt");
  r.critical.dt = g.attribute_double("critical_dt");
  r.critical.body = static_cast<BodyId>(g.attribute_int("critical_body"));
  r.critical.rotational = g.attribute_int("critical_rotational") != 0;
  next_snapshot = g.attribute_int("next_snapshot");
  r.elastic_steps = g.attribute_int("elastic_steps");
  r.elastic_converged = g.attribute_int("elastic_converged") != 0;
  const std::vector<std::int64_t> step = get_ints(g, "history_step");
  const std::vector<double> rows = get_doubles(g, "history", kHistoryColumns);
  if (rows.size() != step.size() * kHistoryColumns) bad(g, "history", "does not match history_step");
  for (std::size_t k = 0; k < step.size(); ++k) {
    const double* x = &rows[k * kHistoryColumns];
    r.history.push_back({step[k], x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9]});
  }
  if (!(r.dt > 0)) bad(g, "dt", "the time step must be positive");
  return r;
}

void write_snapshots(const h5::Group& g, const std::vector<SnapshotRecord>& s, std::size_t blocks) {
  std::vector<double> time, c, r, v;
  for (const SnapshotRecord& x : s) {
    if (x.centroids.size() != 3 * blocks || x.rotations.size() != 4 * blocks || x.velocity.size() != 3 * blocks)
      throw std::invalid_argument("checkpoint: snapshot arrays do not match the block count");
    time.push_back(x.time);
    c.insert(c.end(), x.centroids.begin(), x.centroids.end());
    r.insert(r.end(), x.rotations.begin(), x.rotations.end());
    v.insert(v.end(), x.velocity.begin(), x.velocity.end());
  }
  put(g, "time", time);
  g.write("centroids", c, {s.size(), 3 * blocks});
  g.write("rotations", r, {s.size(), 4 * blocks});
  g.write("velocity", v, {s.size(), 3 * blocks});
  g.set_attribute("blocks", static_cast<std::int64_t>(blocks));
}

std::vector<SnapshotRecord> read_snapshots(const h5::Group& g) {
  const std::int64_t blocks = g.attribute_int("blocks");
  if (blocks < 0) bad(g, "blocks", "negative block count");
  const std::size_t n = static_cast<std::size_t>(blocks);
  const std::vector<double> time = get_doubles(g, "time");
  std::vector<double> c, r, v;
  if (n > 0) {
    c = get_doubles(g, "centroids", 3 * n);
    r = get_doubles(g, "rotations", 4 * n);
    v = get_doubles(g, "velocity", 3 * n);
  }
  const std::size_t s = time.size();
  if (c.size() != s * 3 * n || r.size() != s * 4 * n || v.size() != s * 3 * n)
    bad(g, "centroids", "snapshot arrays do not match");
  std::vector<SnapshotRecord> out(s);
  for (std::size_t k = 0; k < s; ++k) {
    out[k].time = time[k];
    out[k].centroids.assign(c.begin() + static_cast<std::ptrdiff_t>(k * 3 * n),
                            c.begin() + static_cast<std::ptrdiff_t>((k + 1) * 3 * n));
    out[k].rotations.assign(r.begin() + static_cast<std::ptrdiff_t>(k * 4 * n),
                            r.begin() + static_cast<std::ptrdiff_t>((k + 1) * 4 * n));
    out[k].velocity.assign(v.begin() + static_cast<std::ptrdiff_t>(k * 3 * n),
                           v.begin() + static_cast<std::ptrdiff_t>((k + 1) * 3 * n));
  }
  return out;
}

}  // namespace

std::uint64_t text_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  return h;
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& cp) {
  h5::File f = h5::File::create(path);
  f.set_attribute("format", kCheckpointFormat);
  f.set_attribute("format_version", kCheckpointFormatVersion);
  f.set_attribute("talus_version", cp.talus_version);
  f.set_attribute("case_hash", as_int(cp.case_hash));
  f.set_attribute("seed", as_int(cp.seed));
  f.set_attribute("body_count", cp.body_count);
  f.set_attribute("geometry_hash", as_int(cp.geometry_hash));
  f.set_attribute("steps", cp.world.steps);
  // The case text as bytes (an attribute is limited to 64 KiB).
  std::vector<std::int32_t> text(cp.case_json.begin(), cp.case_json.end());
  f.write("case_json", text, {text.size()});
  write_world(f.create_group("world"), cp.world);
  write_contacts(f.create_group("contacts"), cp.contacts);
  write_run(f.create_group("run"), cp.run, cp.next_snapshot);
  write_snapshots(f.create_group("snapshots"), cp.snapshots,
                  cp.snapshots.empty() ? 0 : cp.snapshots.front().velocity.size() / 3);
  if (!cp.study_json.empty()) {
    std::vector<std::int32_t> study(cp.study_json.begin(), cp.study_json.end());
    f.write("study_json", study, {study.size()});
  }
  f.close();
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(file, 0, "", "no such checkpoint file");
  Checkpoint cp;
  try {
    h5::File f = h5::File::open(path);
    if (!f.has_attribute("format") || f.attribute_string("format") != kCheckpointFormat)
      throw InputError(file, 0, "", "not a Talus checkpoint (no root attribute format = \"talus-checkpoint\")");
    const std::int64_t version = f.attribute_int("format_version");
    if (version != kCheckpointFormatVersion)
      throw InputError(file, 0, "",
                       "checkpoint format version " + std::to_string(version) + ", this Talus reads version " +
                           std::to_string(kCheckpointFormatVersion));
    cp.talus_version = f.attribute_string("talus_version");
    if (cp.talus_version != kVersion)
      throw InputError(file, 0, "",
                       "checkpoint written by Talus " + cp.talus_version + ", this is Talus " + kVersion +
                           ": a run continues bit for bit only with the version that started it");
    cp.case_hash = as_uint(f.attribute_int("case_hash"));
    cp.seed = as_uint(f.attribute_int("seed"));
    cp.body_count = f.attribute_int("body_count");
    cp.geometry_hash = as_uint(f.attribute_int("geometry_hash"));
    for (std::int64_t ch : get_ints(f, "case_json")) cp.case_json.push_back(static_cast<char>(ch));
    cp.world = read_world(f.open_group("world"));
    cp.contacts = read_contacts(f.open_group("contacts"));
    cp.run = read_run(f.open_group("run"), cp.next_snapshot);
    cp.snapshots = read_snapshots(f.open_group("snapshots"));
    if (f.exists("study_json"))
      for (std::int64_t ch : get_ints(f, "study_json")) cp.study_json.push_back(static_cast<char>(ch));
    if (cp.run.steps != cp.world.steps) throw std::runtime_error("run/steps does not match world/steps");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(file, 0, "", std::string("not a readable Talus checkpoint (truncated or damaged?): ") + e.what());
  }
  return cp;
}

void check_checkpoint_matches(const Checkpoint& cp, const std::filesystem::path& path, const std::string& case_json,
                              std::uint64_t seed, const engine::World& world) {
  const std::string file = path.string();
  if (cp.case_hash != text_hash(case_json)) {
    std::string which;
    try {
      const nlohmann::json patch =
          nlohmann::json::diff(nlohmann::json::parse(cp.case_json), nlohmann::json::parse(case_json));
      if (!patch.empty()) which = " (first difference at '" + patch.front().value("path", std::string()) + "')";
    } catch (const std::exception&) {}
    throw InputError(
        file, 0, "",
        "checkpoint was written for a different case" + which + ": restart with the same case file and --set options");
  }
  if (cp.seed != seed)
    throw InputError(
        file, 0, "",
        "checkpoint seed " + std::to_string(cp.seed) + " differs from the case seed " + std::to_string(seed));
  if (cp.body_count != world.body_count() || cp.geometry_hash != world.geometry_hash())
    throw InputError(file, 0, "",
                     "checkpoint holds " + std::to_string(cp.body_count) +
                         " blocks of another geometry; the case builds " + std::to_string(world.body_count()) +
                         " blocks" + (cp.body_count == world.body_count() ? " with a different geometry hash" : ""));
}

}  // namespace talus::io
