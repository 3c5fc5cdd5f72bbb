// talus.Body, talus.World, talus.SubContacts: the engine for small scenes, with numpy views of the
// per-body state arrays.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <memory>

#include "app/stage.hpp"
#include "bindings.hpp"
#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "engine/scene.hpp"
#include "interrupt.hpp"

namespace talus::python {

namespace {

using engine::World;

/// View of a per-body Vec3 array of `w` whose element of body 0 is `first` (contiguous, one per body).
py::array body_vectors(const World& w, const Vec3* first, py::handle owner) {
  return view(first ? first->data() : nullptr, static_cast<std::size_t>(w.body_count()), 3, sizeof(Vec3), owner);
}

template <class F>
py::array_t<double> per_body(const World& w, F&& get) {
  std::vector<double> out;
  for (BodyId i = 0; i < w.body_count(); ++i) out.push_back(get(i));
  return copy(out);
}

template <class F>
py::array_t<double> per_body3(const World& w, F&& get) {
  std::vector<double> out;
  for (BodyId i = 0; i < w.body_count(); ++i) {
    const Vec3 v = get(i);
    out.insert(out.end(), {v.x(), v.y(), v.z()});
  }
  return copy(out, 3);
}

const engine::ContactModel* contact_model(const World& w) {
  return dynamic_cast<const engine::ContactModel*>(w.interactions());
}

/// A copy of the sub-contact list at one moment; the numpy arrays are views into this copy.
struct SubContacts {
  engine::SubContactArrays arrays;
};

template <class T>
py::array column(py::object self, const HugePageVector<T>& v, std::size_t cols = 0) {
  return view(reinterpret_cast<const T*>(v.data()), v.size(), cols, sizeof(T), self);
}

py::array vec_column(py::object self, const HugePageVector<Vec3>& v) {
  return view(v.empty() ? nullptr : v[0].data(), v.size(), 3, sizeof(Vec3), self);
}

py::dict energy_dict(const engine::EnergyLedger& e) {
  py::dict d;
  d["kinetic"] = e.kinetic;
  d["elastic"] = e.elastic;
  d["friction"] = e.friction;
  d["damping"] = e.damping;
  d["gravity"] = e.gravity;
  d["applied"] = e.applied;
  d["contact_geometry"] = e.contact_geometry;
  d["balance_error"] = e.balance_error();
  return d;
}

py::dict critical_dict(const engine::CriticalStep& c) {
  py::dict d;
  d["dt"] = c.dt;
  d["body"] = c.body;
  d["rotational"] = c.rotational;
  return d;
}

}  // namespace

py::dict report_dict(const engine::RunReport& r) {
  py::dict d;
  d["steps"] = r.steps;
  d["time"] = r.time;
  d["dt"] = r.dt;
  d["critical"] = critical_dict(r.critical);
  d["converged"] = r.converged;        // relaxations
  d["time_reached"] = r.time_reached;  // dynamic runs
  d["ratio_max"] = r.ratio_max;
  d["ratio_mean"] = r.ratio_mean;
  d["stop_reason"] = r.stop_reason;
  std::vector<std::int64_t> step;
  std::vector<double> cols[10];
  for (const engine::HistoryRecord& h : r.history) {
    step.push_back(h.step);
    const double row[10] = {h.time,    h.ratio_max, h.ratio_mean, h.kinetic,       h.elastic,
                            h.gravity, h.friction,  h.damping,    h.balance_error, h.max_speed};
    for (int k = 0; k < 10; ++k) cols[k].push_back(row[k]);
  }
  py::dict h;
  h["step"] = copy(step);
  const char* names[10] = {"time",    "ratio_max", "ratio_mean", "kinetic",       "elastic",
                           "gravity", "friction",  "damping",    "balance_error", "max_speed"};
  for (int k = 0; k < 10; ++k) h[names[k]] = copy(cols[k]);
  d["history"] = h;
  return d;
}

void bind_engine(py::module_& m) {
  py::class_<engine::BodyDefinition>(m, "Body", R"doc(
How a block enters a World (engine::BodyDefinition): its shape in world coordinates at t = 0 [m], density
[kg/m^3], whether it is fixed (it then moves only with its prescribed velocity), initial (or prescribed)
velocity [m/s] and angular velocity [rad/s, world frame], constant applied force [N] and torque [N m] at the
centroid, and a name.)doc")
      .def(py::init([](const blocks::Polyhedron& shape, double density, bool fixed, const Vec3& velocity,
                       const Vec3& angular_velocity, const Vec3& force, const Vec3& torque, const std::string& name) {
             return engine::BodyDefinition{shape, density, fixed, velocity, angular_velocity, force, torque, name};
           }),
           py::arg("shape"), py::arg("density") = 2600.0, py::arg("fixed") = false, py::arg("velocity") = Vec3::Zero(),
           py::arg("angular_velocity") = Vec3::Zero(), py::arg("force") = Vec3::Zero(),
           py::arg("torque") = Vec3::Zero(), py::arg("name") = "",
           "A body definition; see the class doc for the units.")
      .def_readwrite("shape", &engine::BodyDefinition::shape, "Shape in world coordinates at t = 0 [m].")
      .def_readwrite("density", &engine::BodyDefinition::density, "[kg/m^3]")
      .def_readwrite("fixed", &engine::BodyDefinition::fixed, "Moves only with its prescribed velocity.")
      .def_readwrite("velocity", &engine::BodyDefinition::velocity, "Initial (or prescribed) velocity [m/s].")
      .def_readwrite("angular_velocity", &engine::BodyDefinition::angular_velocity,
                     "Initial (or prescribed) angular velocity, world frame [rad/s].")
      .def_readwrite("force", &engine::BodyDefinition::applied_force, "Constant force at the centroid [N].")
      .def_readwrite("torque", &engine::BodyDefinition::applied_torque, "Constant torque [N m].")
      .def_readwrite("name", &engine::BodyDefinition::name, "Label for messages ('block<id>' if empty).");

  py::class_<SubContacts>(m, "SubContacts", R"doc(
The sub-contacts of a World at one moment, sorted by key (body a, body b, feature id): a copy taken by
World.sub_contacts(), because each contact detection rebuilds the engine's storage. The attributes are
read-only numpy views into that copy, one row per sub-contact.)doc")
      .def(
          "__len__", [](const SubContacts& s) { return s.arrays.size(); }, "Number of sub-contacts.")
      .def_property_readonly(
          "a", [](py::object self) { return column(self, self.cast<const SubContacts&>().arrays.a); },
          "First body (int32).")
      .def_property_readonly(
          "b", [](py::object self) { return column(self, self.cast<const SubContacts&>().arrays.b); },
          "Second body (int32); the normal points from a to b.")
      .def_property_readonly(
          "feature", [](py::object self) { return column(self, self.cast<const SubContacts&>().arrays.feature); },
          "Stable feature id of the touching vertex / edge / face pair (uint64).")
      .def_property_readonly(
          "type",
          [](py::object self) {
            const auto& t = self.cast<const SubContacts&>().arrays.type;
            return view(reinterpret_cast<const std::uint8_t*>(t.data()), t.size(), 0, sizeof(contact::ContactType),
                        self);
          },
          "Contact type code (uint8); talus.CONTACT_TYPES[code] is its name.")
      .def_property_readonly(
          "point", [](py::object self) { return vec_column(self, self.cast<const SubContacts&>().arrays.point); },
          "Contact point, world frame (M, 3) [m].")
      .def_property_readonly(
          "normal", [](py::object self) { return vec_column(self, self.cast<const SubContacts&>().arrays.normal); },
          "Unit normal from a to b (M, 3).")
      .def_property_readonly(
          "area", [](py::object self) { return column(self, self.cast<const SubContacts&>().arrays.area); },
          "Area the joint law acts on (M,) [m^2].")
      .def_property_readonly(
          "overlap", [](py::object self) { return column(self, self.cast<const SubContacts&>().arrays.overlap); },
          "Normal overlap, closing positive (M,) [m].")
      .def_property_readonly(
          "force", [](py::object self) { return vec_column(self, self.cast<const SubContacts&>().arrays.force); },
          "Total force on b, law and dashpot (M, 3) [N]; a receives the opposite.")
      .def_property_readonly(
          "normal_force",
          [](py::object self) { return column(self, self.cast<const SubContacts&>().arrays.normal_force); },
          "Normal force of the law on b, compressive positive (M,) [N].")
      .def_property_readonly(
          "elastic", [](py::object self) { return column(self, self.cast<const SubContacts&>().arrays.elastic); },
          "Elastic energy of the sub-contact spring (M,) [J].")
      .def_property_readonly(
          "events", [](py::object self) { return column(self, self.cast<const SubContacts&>().arrays.events); },
          "Event bits of the last step (uint8): 1 slipping, 2 tensile failure, 4 shear failure, 8 bridge "
          "broken, 16 separated.")
      .def_property_readonly(
          "shear",
          [](py::object self) {
            const auto& h = self.cast<const SubContacts&>().arrays.history;
            return view(h.empty() ? nullptr : h[0].shear.data(), h.size(), 3, sizeof(joints::ContactHistory), self);
          },
          "Stored elastic shear traction of the joint law, world frame (M, 3) [Pa] (force = traction x area).")
      .def_property_readonly(
          "shear_displacement",
          [](py::object self) {
            const auto& h = self.cast<const SubContacts&>().arrays.history;
            return view(h.empty() ? nullptr : h[0].shear_displacement.data(), h.size(), 3,
                        sizeof(joints::ContactHistory), self);
          },
          "Accumulated shear displacement, world frame (M, 3) [m].")
      .def_property_readonly(
          "state",
          [](py::object self) {
            const auto& h = self.cast<const SubContacts&>().arrays.history;
            return view(h.empty() ? nullptr : &h[0].state, h.size(), 0, sizeof(joints::ContactHistory), self);
          },
          "Persistent state bits (uint32): 1 residual strength, 2 broken bridge, 4 peak reached.");

  py::list types;
  for (int t = 0; t <= static_cast<int>(contact::ContactType::SphereVertex); ++t)
    types.append(contact::to_string(static_cast<contact::ContactType>(t)));
  m.attr("CONTACT_TYPES") = py::tuple(types);

  py::class_<World>(m, "World", R"doc(
The mechanical world (engine::World): rigid convex blocks, the explicit time step and, once contacts are
installed, the joint laws between them. Build one from Body definitions, from a case's [[block]]s
(World.from_case) or take Run.world after the 'mechanics' stage. The per-body state properties are
read-only numpy views of the engine's arrays (no copy; they follow the state as the world steps).)doc")
      .def(py::init([](const std::vector<engine::BodyDefinition>& bodies, const Vec3& gravity) {
             auto w = std::make_unique<World>(gravity);
             for (const engine::BodyDefinition& b : bodies) w->add_body(b);
             return w;
           }),
           py::arg("bodies"), py::arg("gravity") = Vec3(0, 0, -9.81), R"doc(
A world of `bodies` (a list of Body) under `gravity` [m/s^2]. No contacts yet: call install_contacts.
Raises InputError for a body without volume or a non-positive density.)doc")
      .def_static(
          "from_case",
          [](const io::Case& c, const blocks::Model* model) {
            const engine::MechanicsSettings& ms = c.mechanics;
            if (!model && ms.blocks.empty())
              throw InputError(c.file, 0, "block", "World.from_case needs blocks: give [[block]] tables or a model");
            auto w =
                std::make_unique<World>(model ? engine::build_world(*model, c.rock, ms.gravity,
                                                                    engine::assign_boundary_conditions(
                                                                        *model, c.model.domain, ms.boundary_conditions))
                                              : engine::build_world(ms.blocks, c.rock, ms.gravity));
            engine::install_contacts(*w, app::contact_settings(c, model));
            return w;
          },
          py::arg("case"), py::arg("model") = nullptr, R"doc(
The world the 'mechanics' stage builds: from `model` (a cut Model, with the case's [boundary_conditions]:
by default the blocks on the base fixed, those on the sides rollers) or from the case's [[block]]s, with the contacts of [contact] and
[joint] installed (per fracture the joint set's overrides).)doc")
      .def(
          "install_contacts",
          [](World& w, const io::Case& c, const blocks::Model* model) {
            engine::install_contacts(w, app::contact_settings(c, model));
          },
          py::arg("case"), py::arg("model") = nullptr, R"doc(
Installs contact detection and the joint laws of the case ([contact], [joint], the contact keys of
[mechanics]; with a model, the per-joint-set overrides). Replaces any earlier contacts.)doc")
      .def(
          "run",
          [](World& w, const io::Case& c, py::object progress, double progress_interval) {
            app::Progress bar(true, false);
            ProgressBridge bridge(bar, progress, progress_interval);
            StopSignals signals;
            engine::RunControl control;
            control.stop = &stop_flag();
            engine::RunReport rep;
            {
              py::gil_scoped_release release;
              bool begun = false;
              rep = engine::run(
                  w, c.mechanics,
                  [&](std::int64_t done, std::int64_t total) {
                    if (!begun) bar.begin("mechanics", double(total)), begun = true;
                    bar.update(double(done));
                  },
                  control);
              bar.end();
            }
            bridge.rethrow();
            if (signals.interrupted())
              raise_keyboard_interrupt("World.run stopped at step " + std::to_string(w.steps()) + " by SIGINT");
            return report_dict(rep);
          },
          py::arg("case"), py::arg("progress") = py::none(), py::arg("progress_interval") = 0.1, R"doc(
Runs the world as the case's [mechanics] says (relax to equilibrium or dynamic for `time`), with the GIL
released; returns the run report: steps, time [s], dt [s], critical (dt, body, rotational), converged,
ratio_max, ratio_mean, stop_reason, history (arrays: step, time [s], ratio_max, ratio_mean, kinetic,
elastic, gravity, friction, damping [J], balance_error, max_speed [m/s]). `progress(stage, done, total,
final)` is called at most once per `progress_interval` seconds (0: after every step) and once at the end. Ctrl-C stops the run after the current step and raises
KeyboardInterrupt. Raises NumericalError on instability.)doc")
      .def(
          "step",
          [](World& w, double dt, std::int64_t n) {
            py::gil_scoped_release release;
            for (std::int64_t k = 0; k < n; ++k) w.step(dt);
          },
          py::arg("dt"), py::arg("n") = 1,
          "Advances n steps of dt [s] (GIL released). Raises NumericalError on instability.")
      .def(
          "set_damping",
          [](World& w, const std::string& kind, double alpha) {
            const engine::DampingKind k = kind == "local" ? engine::DampingKind::Local
                : kind == "combined"                      ? engine::DampingKind::Combined
                : kind == "none"
                ? engine::DampingKind::None
                : throw InputError("", 0, "damping", "expected 'none', 'local' or 'combined', got '" + kind + "'");
            w.set_damping(k, alpha);
          },
          py::arg("kind"), py::arg("alpha") = 0.8,
          "Body damping: 'none', 'local' or 'combined' with coefficient alpha in [0, 1).")
      .def(
          "critical_step",
          [](const World& w, double k) {
            if (!(k > 0)) {
              const engine::Interactions* i = w.interactions();
              k = i ? i->stiffness_scale() : 0.0;
            }
            return critical_dict(w.critical_step(k));
          },
          py::arg("stiffness_per_area") = 0.0, R"doc(
Critical time step estimate for contact stiffness per area k [Pa/m] (default: the installed contacts'
largest): dt [s], the limiting body, and whether rotation limits it.)doc")
      .def(
          "sub_contacts",
          [](const World& w) {
            const engine::ContactModel* c = contact_model(w);
            if (!c) throw InputError("", 0, "", "the world has no contacts installed (World.install_contacts)");
            return SubContacts{c->sub_contacts()};
          },
          "A copy of the sub-contacts now (SubContacts). Raises InputError when no contacts are installed.")
      .def(
          "contact_counters",
          [](const World& w) {
            const engine::ContactModel* c = contact_model(w);
            py::dict d;
            if (!c) return d;
            const contact::NarrowPhaseCounters n = c->counters();
            d["pairs_tested"] = n.pairs_tested;
            d["contacts"] = n.contacts;
            d["fallbacks"] = n.fallbacks;
            d["failures"] = n.failures;
            d["slipping"] = c->slipping_count();
            d["detections"] = c->detections();
            d["broad_phase_rebuilds"] = c->broad_phase_rebuilds();
            return d;
          },
          "Narrow-phase counters and contact bookkeeping (the summary's contact keys); {} without contacts.")
      .def_property_readonly("body_count", &World::body_count, "Number of bodies.")
      .def_property_readonly("time", &World::time, "Simulated time [s].")
      .def_property_readonly("steps", &World::steps, "Steps taken.")
      .def_property_readonly(
          "gravity", [](const World& w) { return Vec3(w.gravity()); }, "Gravity [m/s^2].")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            const World& w = self.cast<const World&>();
            return body_vectors(w, w.body_count() ? &w.position(0) : nullptr, self);
          },
          "Centroids (B, 3) [m]: view.")
      .def_property_readonly(
          "velocities",
          [](py::object self) {
            const World& w = self.cast<const World&>();
            return body_vectors(w, w.body_count() ? &w.velocity(0) : nullptr, self);
          },
          "Velocities at the last half step (B, 3) [m/s]: view.")
      .def_property_readonly(
          "angular_velocities",
          [](py::object self) {
            const World& w = self.cast<const World&>();
            return body_vectors(w, w.body_count() ? &w.angular_velocity(0) : nullptr, self);
          },
          "Angular velocities, world frame (B, 3) [rad/s]: view.")
      .def_property_readonly(
          "unbalanced_forces",
          [](py::object self) {
            const World& w = self.cast<const World&>();
            return body_vectors(w, w.body_count() ? &w.unbalanced_force(0) : nullptr, self);
          },
          "Total force of the last step before damping (B, 3) [N]: view.")
      .def_property_readonly(
          "orientations",
          [](py::object self) {
            const World& w = self.cast<const World&>();
            const Quat* q = w.body_count() ? &w.orientation(0) : nullptr;
            return view(q ? q->coeffs().data() : nullptr, static_cast<std::size_t>(w.body_count()), 4, sizeof(Quat),
                        self);
          },
          "Orientation of each principal frame as unit quaternions in Eigen's storage order (x, y, z, w), "
          "scipy's order (B, 4): view. (results.h5 stores rotations as (w, x, y, z).)")
      .def_property_readonly(
          "displacements", [](const World& w) { return per_body3(w, [&](BodyId i) { return w.displacement(i); }); },
          "Displacement of each centroid since t = 0 (B, 3) [m] (copy).")
      .def_property_readonly(
          "rotation_angles", [](const World& w) { return per_body(w, [&](BodyId i) { return w.rotation_angle(i); }); },
          "Angle of the rotation since t = 0 (B,) [rad] (copy).")
      .def_property_readonly(
          "masses", [](const World& w) { return per_body(w, [&](BodyId i) { return w.mass(i); }); },
          "Real masses (B,) [kg] (copy).")
      .def_property_readonly(
          "contact_force_magnitudes",
          [](const World& w) { return per_body(w, [&](BodyId i) { return w.contact_force_magnitude(i); }); },
          "Sum of the contact force magnitudes on each body in the last step (B,) [N] (copy).")
      .def_property_readonly(
          "fixed",
          [](const World& w) {
            std::vector<bool> f;
            for (BodyId i = 0; i < w.body_count(); ++i) f.push_back(w.fixed(i));
            py::array_t<bool> a(static_cast<py::ssize_t>(f.size()));
            for (std::size_t i = 0; i < f.size(); ++i) a.mutable_data()[i] = f[i];
            return a;
          },
          "Whether each body is fixed (B,) bool (copy).")
      .def_property_readonly(
          "names",
          [](const World& w) {
            std::vector<std::string> n;
            for (BodyId i = 0; i < w.body_count(); ++i) n.push_back(w.name(i));
            return n;
          },
          "Body names.")
      .def(
          "energy", [](const World& w) { return energy_dict(w.energy()); }, R"doc(
The energy ledger [J]: kinetic, elastic, friction, damping, gravity (work of gravity), applied,
contact_geometry, and balance_error [-] (docs/engine.md, "Energy").)doc")
      .def("world_shape", &World::world_shape, py::arg("body"), "Shape of body i in world coordinates now (a copy).")
      .def("local_shape", &World::local_shape, py::arg("body"), py::return_value_policy::reference_internal,
           "Shape of body i in its principal frame (refers into the world).")
      .def("state_hash", &World::state_hash, "Hash of the complete dynamic state (compares runs bitwise).")
      .def("__repr__", [](const World& w) {
        return "<talus.World: " + std::to_string(w.body_count()) + " bodies, t = " + std::to_string(w.time()) + " s, " +
            std::to_string(w.steps()) + " steps>";
      });
}

}  // namespace talus::python
