/// Stage "cut": builds the blocks of the case's domain and fractures (blocks::cut), writes results.h5 /
/// results.xdmf and adds the `blocks` summary keys (docs/summary/blocks.md). The stage's wall time is
/// timing.cut_s (cutting + writing); timing.cut_write_s is the part spent writing results.h5/.xdmf.
/// On ranks (ctx.comm of more than one rank) every rank cuts its share (blocks::cut_on_ranks, the same
/// model as the serial cut), rank 0 assembles it, writes the results and adds `parallel.cut`.
#include "app/stage.hpp"
#include "blocks/cut_ranks.hpp"
#include "blocks/cutter.hpp"

namespace talus::app {

namespace {

void report_ranks(nlohmann::json& p, const blocks::RankCutReport& r) {
  p["split"] = r.split;
  p["shared_pieces"] = r.shared_pieces;
  p["cuts_before_split"] = r.cuts_before_split;
  p["blocks_per_rank"] = r.blocks_per_rank;
  p["seconds_per_rank"] = r.seconds_per_rank;
}

}  // namespace

bool runs_on_every_rank(const std::string& stage) { return stage == "cut"; }

void run_cut(RunContext& ctx) {
  const Comm& comm = *ctx.comm;
  if (comm.size() > 1) {
    blocks::RankCutReport report;
    blocks::Model model = blocks::cut_on_ranks(ctx.kase.model, ctx.kase.seed, comm, &report);
    if (!comm.root()) {
      ctx.model = std::move(model);
      return;
    }
    report_ranks(ctx.summary["parallel"]["cut"], report);
    ctx.model = std::move(model);
  } else {
    ctx.model = blocks::cut(ctx.kase.model, ctx.kase.seed);
  }
  const blocks::Model& model = *ctx.model;

  nlohmann::json& b = ctx.summary["blocks"];
  b["count"] = model.blocks.size();
  b["volume_total"] = model.stats.volume_total;
  b["volume_min"] = model.stats.volume_min;
  b["volume_max"] = model.stats.volume_max;
  b["faces_total"] = model.stats.faces_total;
  b["fractures"] = model.fractures.size();
  b["slivers_merged"] = model.stats.slivers_merged;
  b["slivers_reported"] = model.stats.slivers_reported;
  b["intact_volume"] = model.stats.intact_volume;
  b["excavated_volume"] = model.stats.excavated_volume;
  b["tolerance"] = model.tolerance;

  Stopwatch write;
  ctx.results.emplace(ctx.out_dir, model, ctx.kase.name);
  ctx.times.add("cut_write", write.seconds());
}

}  // namespace talus::app
