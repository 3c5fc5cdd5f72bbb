#pragma once
/// The parts of the module `talus._talus`, one function per layer bound (python/src/bind_*.cpp). A new
/// layer's bindings (flow/ of issue 24: heads, fluxes, the permeability tensor) get a bind_<layer>.cpp
/// and a line in module.cpp.
#include "convert.hpp"
#include "engine/run.hpp"

namespace talus::python {

void bind_io(py::module_& m);      ///< Case
void bind_blocks(py::module_& m);  ///< Polyhedron, Model, cut
void bind_engine(py::module_& m);  ///< Body, World, SubContacts
void bind_app(py::module_& m);     ///< Run

/// A run report as a dict with the history as numpy arrays (World.run, Run.report).
py::dict report_dict(const engine::RunReport& r);

}  // namespace talus::python
