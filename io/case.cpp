#include "io/case.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "io/read_sections.hpp"

namespace talus::io {

namespace {

bool valid_name(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  return std::all_of(s.begin(), s.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '.' || ch == '_' ||
        ch == '-';
  });
}

std::string stage_list() {
  std::string s;
  for (auto n : kStageNames) s += (s.empty() ? "\"" : ", \"") + std::string(n) + "\"";
  return s;
}

// Reads [case] (name, stages, description) and fills c.name and c.stages.
void read_case_table(CaseTable& root, Case& c) {
  // The default name: the file stem, or "case" when the stem is no valid name (e.g. "<dict>").
  std::string stem = std::filesystem::path(c.file).stem().string();
  if (!valid_name(stem)) stem = "case";
  std::optional<CaseTable> t = root.table("case");
  std::vector<std::string> stages;
  bool stages_given = false;
  if (t) {
    c.name = t->string("name", stem);
    if (!valid_name(c.name))
      throw t->error("name",
                     "expected a name made of letters, digits, '.', '_' or '-' (it names the output folder), got \"" +
                         c.name + "\"");
    t->string("description", "");
    if (t->has("stages")) {
      stages_given = true;
      stages = t->strings("stages", {});
      if (stages.empty()) throw t->error("stages", "expected at least one stage out of " + stage_list());
      for (std::size_t i = 0; i < stages.size(); ++i) {
        if (std::find(kStageNames.begin(), kStageNames.end(), stages[i]) == kStageNames.end())
          throw t->error("stages", "expected stages out of " + stage_list() + ", got \"" + stages[i] + "\"");
        if (std::find(stages.begin(), stages.begin() + static_cast<long>(i), stages[i]) !=
            stages.begin() + static_cast<long>(i))
          throw t->error("stages", "stage \"" + stages[i] + "\" is listed twice");
      }
    }
    t->finish();
  } else {
    c.name = stem;
  }
  if (!stages_given) {
    // Default: the stages whose sections the case has, in their natural order. A flow case without
    // key-block or mechanics sections needs no blocks: the flow stage builds its network from the fractures.
    const bool flow_only = root.has("flow") && !root.has("keyblock") && !root.has("mechanics");
    if (root.has("domain") && !flow_only) stages.push_back("cut");
    if (root.has("keyblock")) stages.push_back("keyblock");
    if (root.has("mechanics")) stages.push_back("mechanics");
    if (root.has("flow")) stages.push_back("flow");
  }
  c.stages = std::move(stages);
}

bool is_override_key(const std::string& key, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    const std::string path = o.substr(0, eq);
    // The key is the overridden value, lies inside it, or is a table the override created.
    if (key == path || key.rfind(path + ".", 0) == 0 || path.rfind(key + ".", 0) == 0 || path.rfind(key + "[", 0) == 0)
      return true;
  }
  return false;
}

}  // namespace

Case load_case(const std::string& path, const std::vector<std::string>& overrides) {
  return load_case_document(parse_toml_file(path), path, overrides);
}

Case load_case_document(TomlValue document, const std::string& file, const std::vector<std::string>& overrides) {
  Case c;
  c.file = file;
  c.resolved = std::move(document);
  for (const auto& o : overrides) apply_override(c.resolved, o);
  try {
    CaseTable root = CaseTable::root(c.resolved, file);
    const std::int64_t seed = root.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max());
    c.seed = static_cast<std::uint64_t>(seed);
    read_case_table(root, c);
    std::vector<CaseTable> joint_sets = root.tables("joint_set");
    read_model_sections(root, joint_sets, c);
    read_mechanics_sections(root, joint_sets, c);
    read_keyblock_sections(root, joint_sets, c);
    read_flow_sections(root, c);
    root.finish();
    for (const auto& js : joint_sets) js.finish();
    // After finish(): a misspelt section is reported as unknown rather than as "no stage".
    if (c.stages.empty())
      throw InputError(c.file, root.line(), "case.stages",
                       "the case runs no stage: give a [domain] to cut, or list [case] stages out of " + stage_list());
  } catch (const InputError& e) {
    // A value that came from --set has no line in the file: name --set instead of a misleading line.
    if (!e.key().empty() && is_override_key(e.key(), overrides)) {
      std::string what = e.what();
      const std::string prefix = "key '" + e.key() + "': ";
      if (auto p = what.find(prefix); p != std::string::npos) what = what.substr(p + prefix.size());
      throw InputError("--set", 0, e.key(), what);
    }
    throw;
  }
  return c;
}

}  // namespace talus::io
