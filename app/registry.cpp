#include <map>

#include "app/stage.hpp"

namespace talus::app {

StageFunction find_stage(const std::string& name) {
  static const std::map<std::string, StageFunction> stages = {
      {"cut", run_cut},
      {"keyblock", run_keyblock},
      {"mechanics", run_mechanics},
      {"flow", run_flow},
  };
  if (auto it = stages.find(name); it != stages.end()) return it->second;
  std::string known;
  for (const auto& [n, f] : stages) {
    (void)f;
    known += (known.empty() ? "\"" : ", \"") + n + "\"";
  }
  throw InputError("", 0, "case.stages", "unknown stage \"" + name + "\"; expected one of " + known);
}

}  // namespace talus::app
