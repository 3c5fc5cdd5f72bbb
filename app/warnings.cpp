#include <cstdio>

#include "app/stage.hpp"
#include "io/summary.hpp"

namespace talus::app {

void warn_now(RunContext& ctx, const std::string& message) {
  io::add_warning(ctx.summary, message);
  const nlohmann::json& w = ctx.summary["warnings"];
  std::size_t done = ctx.warnings_printed ? *ctx.warnings_printed : 0;
  for (; done < w.size(); ++done) std::fprintf(stderr, "talus: warning: %s\n", w[done].get<std::string>().c_str());
  if (ctx.warnings_printed) *ctx.warnings_printed = done;
}

}  // namespace talus::app
