#pragma once
/// A validated case: every section of the case file read into the settings structs of the layers.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "blocks/settings.hpp"
#include "contact/settings.hpp"
#include "engine/settings.hpp"
#include "flow/settings.hpp"
#include "io/case_reader.hpp"
#include "joints/settings.hpp"
#include "keyblock/settings.hpp"

namespace talus::io {

/// Every stage `talus run` knows, in the order it runs them when the case does not list `[case] stages`.
/// app/registry.cpp maps each name to its function.
inline constexpr std::array<std::string_view, 4> kStageNames = {"cut", "keyblock", "mechanics", "flow"};

struct Case {
  std::string file;                     ///< path of the case file as given
  std::string name;                     ///< [case] name; the file stem unless set ([A-Za-z0-9._-]+)
  std::uint64_t seed = 1;               ///< seed of every random generator
  std::vector<std::string> stages;      ///< stages `talus run` executes, in order
  blocks::ModelSettings model;          ///< [domain], [[joint_set]], [[fracture]], ...
  joints::JointSettings joint;          ///< [joint]
  engine::RockSettings rock;            ///< [rock]
  engine::MechanicsSettings mechanics;  ///< [mechanics], [[block]]
  contact::ContactSettings contact;     ///< [contact]
  keyblock::KeyblockSettings keyblock;  ///< [keyblock]
  flow::FlowSettings flow;              ///< [flow]
  TomlValue resolved;                   ///< the case after --set overrides (echoed into summary.json)
};

/// Loads a case file, applies the `key.path=value` overrides in order, reads the common keys (`seed`,
/// `[case]`) and every layer's sections (io/read_sections.hpp), and reports any unknown key. Throws
/// InputError naming file, line and key (file "--set" for a bad override).
Case load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// load_case of a document already in memory (the Python bindings' dict), named `file` in messages; the
/// default case name is its stem, or "case". Values without a line in a file are reported with line 0.
Case load_case_document(TomlValue document, const std::string& file, const std::vector<std::string>& overrides = {});

}  // namespace talus::io
