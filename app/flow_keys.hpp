#pragma once
/// summary.json pieces of the flow stage (docs/summary/flow.md), shared by the plain and the coupled flow runs
/// (app/stage_flow.cpp, app/stage_coupling.cpp).
#include <array>

#include <nlohmann/json.hpp>

#include "app/stage.hpp"
#include "flow/flow.hpp"

namespace talus::app {

nlohmann::json matrix_json(const Mat3& m);                      ///< rows
nlohmann::json face_json(const std::array<double, 6>& v);       ///< {"x-": ..., ...}
nlohmann::json network_json(const flow::Network& n);            ///< flow.network.*
nlohmann::json tensor_json(const flow::PermeabilityTensor& k);  ///< flow.tensor.*

/// The coupled flow run of [flow.coupling] (app/stage_coupling.cpp): apertures from the joint states of the
/// mechanics, at every boundary stress state of the case or at the state the mechanics stage left.
void run_coupled_flow(RunContext& ctx);

}  // namespace talus::app
