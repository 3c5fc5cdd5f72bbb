#pragma once
/// Flow results for ParaView and for people: `<stem>.h5` + `<stem>.xdmf` (the fracture mesh or the graph
/// with head, pressure, flux and velocity; layout in docs/io.md, "Flow results") and a PNG of the
/// network coloured by flux. All written atomically.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "flow/flow.hpp"

namespace talus::io {

/// Writes `<dir>/<stem>.h5` and `<dir>/<stem>.xdmf` for `run`. Throws std::runtime_error on I/O failure.
void write_flow_results(const std::filesystem::path& dir, const std::string& stem, const flow::FlowRun& run,
                        const flow::Fluid& fluid, const std::string& case_name);

/// A node or element field of a flow discretisation (one value, or three for a vector, per node / element).
struct FlowField {
  std::string name, unit;  ///< dataset and ParaView array name; unit stored as attribute `unit`
  int components = 1;      ///< 1 or 3
  std::vector<double> values;
};

/// The results of a coupled flow run, one set of fields per boundary stress state: `<stem>.h5` holds the mesh
/// (or graph) and the fracture ids once, `<stem>_state_NNN.h5` the fields of state NNN (coupled_state_file),
/// and `<stem>.xdmf` a temporal collection of one grid per state (time = state index) for ParaView. Each file
/// is written atomically; an interrupted study keeps the state files it finished.
void write_coupled_mesh(const std::filesystem::path& dir, const std::string& stem, const flow::Network& net,
                        const flow::Discretisation& d, const std::string& case_name);
std::string coupled_state_file(const std::string& stem, std::size_t state);
void write_coupled_state(const std::filesystem::path& dir, const std::string& stem, std::size_t state,
                         const std::vector<FlowField>& node, const std::vector<FlowField>& element);
/// The XDMF of states `states` (their files must exist), every state with the fields `node`, `element` (their
/// names, units and components; the values are not read).
void write_coupled_xdmf(const std::filesystem::path& dir, const std::string& stem, const flow::Discretisation& d,
                        const std::vector<std::size_t>& states, const std::vector<FlowField>& node,
                        const std::vector<FlowField>& element);

/// Draws every network fracture as a polygon coloured by log10 of its mean flux per unit width [m^2/s]
/// (the face solve, else the x-gradient solve of the tensor) into `png`. Returns a warning instead of
/// failing when gnuplot is missing or fails.
std::optional<std::string> write_network_png(const flow::FlowRun& run, const std::filesystem::path& png);

}  // namespace talus::io
