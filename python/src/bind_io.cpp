// talus.Case: a validated case (io::Case) loaded from a file or a dict, with overrides.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>

#include "bindings.hpp"
#include "io/case.hpp"
#include "io/summary.hpp"

namespace talus::python {

namespace {

std::shared_ptr<io::Case> load_file(const std::filesystem::path& path, py::handle overrides) {
  const std::vector<std::string> sets = override_strings(overrides);
  py::gil_scoped_release release;
  return std::make_shared<io::Case>(io::load_case(path.string(), sets));
}

std::shared_ptr<io::Case> load_dict(const py::dict& d, py::handle overrides, const std::string& source) {
  io::TomlValue doc = to_toml(d, "", source);
  const std::vector<std::string> sets = override_strings(overrides);
  return std::make_shared<io::Case>(io::load_case_document(std::move(doc), source, sets));
}

}  // namespace

void bind_io(py::module_& m) {
  py::class_<io::Case, std::shared_ptr<io::Case>>(m, "Case", R"doc(
A validated case: every section of a case file read into the settings of the layers, exactly as
`talus run` reads it (docs/cases.md lists the keys). Load one with talus.load_case (a file or a dict);
a bad key raises talus.InputError naming file, line and key.)doc")
      .def_static("load", &load_file, py::arg("path"), py::arg("overrides") = py::none(), R"doc(
Loads a case file (TOML). `overrides`: a list of 'key.path=value' strings (the CLI's --set, value in
TOML syntax) or a dict {'key.path': value}, applied in order. Raises InputError (file, line, key).)doc")
      .def_static("from_dict", &load_dict, py::arg("case"), py::arg("overrides") = py::none(),
                  py::arg("source") = "<dict>", R"doc(
Reads a case given as a dict with the keys of a case file ({'domain': {'type': 'box', ...},
'joint_set': [{...}, ...]}); lists of dicts are arrays of tables. `source` names it in messages
(line 0: a dict has no lines). Raises InputError naming the dotted key.)doc")
      .def(
          "with_overrides",
          [](const io::Case& c, py::handle overrides) {
            return std::make_shared<io::Case>(io::load_case_document(c.resolved, c.file, override_strings(overrides)));
          },
          py::arg("overrides"), R"doc(
A new Case: this one's resolved keys with more overrides applied (list of 'key=value' or dict), checked
again as a whole. The usual step of a parameter sweep.)doc")
      .def_property_readonly(
          "file", [](const io::Case& c) { return c.file; },
          "Path of the case file as given, or the dict's source name.")
      .def_property_readonly(
          "name", [](const io::Case& c) { return c.name; }, "[case] name (names the default output folder).")
      .def_property_readonly(
          "seed", [](const io::Case& c) { return c.seed; }, "Seed of every random generator.")
      .def_property_readonly(
          "stages", [](const io::Case& c) { return c.stages; }, "Stages `talus run` executes, in order.")
      .def(
          "to_dict", [](const io::Case& c) { return to_python(io::toml_to_json(c.resolved)); },
          "The resolved case (after overrides) as a dict: the summary's 'case' key.")
      .def("__repr__", [](const io::Case& c) {
        std::string s;
        for (const auto& x : c.stages) s += (s.empty() ? "" : ", ") + x;
        return "<talus.Case '" + c.name + "' from " + c.file + ", stages: " + s + ">";
      });
}

}  // namespace talus::python
