#pragma once
/// Flow results for ParaView and for people: `<stem>.h5` + `<stem>.xdmf` (the fracture mesh or the graph
/// with head, pressure, flux and velocity; layout in docs/io.md, "Flow results") and a PNG of the
/// network coloured by flux. All written atomically.
#include <filesystem>
#include <optional>
#include <string>

#include "flow/flow.hpp"

namespace talus::io {

/// Writes `<dir>/<stem>.h5` and `<dir>/<stem>.xdmf` for `run`. Throws std::runtime_error on I/O failure.
void write_flow_results(const std::filesystem::path& dir, const std::string& stem, const flow::FlowRun& run,
                        const flow::Fluid& fluid, const std::string& case_name);

/// Draws every network fracture as a polygon coloured by log10 of its mean flux per unit width [m^2/s]
/// (the face solve, else the x-gradient solve of the tensor) into `png`. Returns a warning instead of
/// failing when gnuplot is missing or fails.
std::optional<std::string> write_network_png(const flow::FlowRun& run, const std::filesystem::path& png);

}  // namespace talus::io
