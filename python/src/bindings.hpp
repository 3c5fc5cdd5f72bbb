#pragma once
/// The parts of the module `talus._talus`, one function per layer bound (python/src/bind_*.cpp). A new
/// layer's bindings get a bind_<layer>.cpp and a line in module.cpp.
#include <memory>

#include "convert.hpp"
#include "engine/run.hpp"

namespace talus::flow {
struct FlowRun;
struct FlowSettings;
}  // namespace talus::flow

namespace talus::python {

void bind_io(py::module_& m);      ///< Case
void bind_blocks(py::module_& m);  ///< Polyhedron, Model, cut
void bind_engine(py::module_& m);  ///< Body, World, SubContacts
void bind_flow(py::module_& m);    ///< FlowNetwork, PermeabilityTensor, FlowResults, flow
void bind_app(py::module_& m);     ///< Run

/// A run report as a dict with the history as numpy arrays (World.run, Run.report).
py::dict report_dict(const engine::RunReport& r);

/// talus.FlowResults of a flow run made under `settings` (Run.flow, talus.flow).
py::object flow_results(std::shared_ptr<const flow::FlowRun> run, const flow::FlowSettings& settings);

}  // namespace talus::python
