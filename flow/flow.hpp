#pragma once
/// talus::flow: steady Darcy flow through a fracture network (docs/flow.md). The whole pipeline for
/// library users, and its parts:
///
///   flow::FlowSettings s;  s.discretisation = "mesh";  s.tensor = true;
///   s.boundary = {{flow::BoxFace::XMin, 1.0}, {flow::BoxFace::XMax, 0.0}};
///   flow::FlowRun r = flow::run_flow(blocks::generate_fractures(model, seed), lo, hi, s, seed);
///   r.faces->inflow;  r.tensor->permeability;
///
/// Network (flow/network.hpp) -> apertures (flow/aperture.hpp) -> discretisation (flow/discretisation.hpp)
/// -> linear system (flow/system.hpp, solvers flow/solver.hpp) -> fluxes and the permeability tensor.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flow/aperture.hpp"
#include "flow/discretisation.hpp"
#include "flow/network.hpp"
#include "flow/settings.hpp"
#include "flow/system.hpp"

namespace talus::flow {

struct Fluid {
  double viscosity = 1e-3;  ///< mu [Pa s]
  double density = 1000.0;  ///< rho [kg/m^3]
  double gravity = 9.81;    ///< g [m/s^2]
  double rho_g() const { return density * gravity; }
};

/// Cubic law: transmissivity of a fracture of hydraulic aperture b, T = rho g b^3 / (12 mu) [m^2/s].
inline double transmissivity(double b, const Fluid& f) { return f.rho_g() * b * b * b / (12.0 * f.viscosity); }
/// T per element of `d` from the hydraulic aperture of each network fracture [m^2/s].
std::vector<double> element_transmissivity(const Discretisation& d, std::span<const double> aperture,
                                           const Fluid& fluid);

/// Equivalent permeability of the rock mass from three orthogonal unit head gradients applied as a linear
/// head on every boundary node; the mean Darcy flux is the first moment of the boundary reactions,
/// <q> = -(1/V) sum_i x_i r_i (exact for the discrete system, docs/flow.md).
struct PermeabilityTensor {
  Mat3 conductivity = Mat3::Zero();    ///< K [m/s]: column k is <q> for -grad h = e_k
  Mat3 permeability = Mat3::Zero();    ///< k = K mu / (rho g) [m^2]
  Mat3 symmetric = Mat3::Zero();       ///< (k + k^T) / 2 [m^2]
  double asymmetry = 0.0;              ///< |k - k^T|_F / |k|_F [-]
  Vec3 principal = Vec3::Zero();       ///< eigenvalues of `symmetric`, largest first [m^2]
  Mat3 directions = Mat3::Identity();  ///< unit eigenvectors (columns, same order) [-]
  /// Net flow out through each BoxFace for each gradient [m^3/s] (directional flows).
  std::array<std::array<double, 6>, 3> face_outflow{};
  double balance_error = 0.0;  ///< largest imbalance of the three solves / largest of their inflows [-]
  std::array<SolveReport, 3> reports;
  std::array<std::vector<double>, 3> heads;  ///< head per node of each gradient [m]
  long unknowns = 0;                         ///< free heads of the tensor system
};

/// Runs the three gradients on one system (one factorisation, three right-hand sides).
PermeabilityTensor permeability_tensor(const Discretisation& d, std::span<const double> t, const Network& net,
                                       const Fluid& fluid, const std::string& solver, double tolerance,
                                       int max_iterations);
/// The fixed nodes of the tensor solves (every node on a box face); build the FlowSystem of the tensor on
/// its `fixed`.
Boundary tensor_boundary(const Discretisation& d, const Network& net);
/// The three gradients on `sys`, built on tensor_boundary(d, net).fixed with its transmissivity set: a
/// re-solve with new apertures is sys.set_transmissivity(t) and this call (no new analysis).
PermeabilityTensor permeability_tensor(FlowSystem& sys, const Discretisation& d, const Network& net,
                                       const Fluid& fluid);

/// The face solve on `sys` (built on b.fixed, transmissivity set) with the heads of `b`: heads, reactions,
/// the net flow entering through each face (`face_inflow`), inflow, outflow and balance error (a warning
/// into `warnings` above 1e-7, NumericalError above 1e-3). `percolates` false: the exact answer, no flow.
HeadSolution solve_faces(FlowSystem& sys, const Boundary& b, bool percolates, std::array<double, 6>& face_inflow,
                         std::vector<std::string>& warnings);

/// Per element: Darcy flux per unit width -T grad h in 3D [m^2/s] for triangles (3 values); flow rate
/// along the pipe [m^3/s] for pipes (1 value).
std::vector<double> element_flux(const Discretisation& d, std::span<const double> t, std::span<const double> head);

/// Everything a flow run produced.
struct FlowRun {
  Network network;
  Apertures apertures;
  Discretisation disc;
  std::vector<double> transmissivity;   ///< per element [m^2/s]
  Boundary boundary;                    ///< face conditions (empty without [[flow.boundary]])
  std::optional<HeadSolution> faces;    ///< the solve with the face conditions
  std::array<double, 6> face_inflow{};  ///< net flow entering through each face in that solve [m^3/s]
  /// Some cluster touches two faces of different head: flow can pass (decided on the network, so a
  /// non-percolating network reports exactly zero flow, not round-off).
  bool percolates = false;
  long inactive_nodes = 0;       ///< nodes of clusters touching no face with a condition (head 0, no flow)
  long unknowns = 0;             ///< free heads of the face solve
  std::size_t system_bytes = 0;  ///< memory of that system (matrix, slots, vectors) [bytes]
  std::optional<PermeabilityTensor> tensor;
  std::string solver;                                         ///< solver used ("cg" / "cholmod"; "auto" resolved)
  double element_size = 0.0;                                  ///< mesh element size used [m]
  double network_s = 0.0, discretise_s = 0.0, solve_s = 0.0;  ///< wall times [s]
  /// Process CPU times of the same parts [s] (all threads; on a shared machine the fairer measure).
  double network_cpu_s = 0.0, discretise_cpu_s = 0.0, solve_cpu_s = 0.0;
  std::vector<std::string> warnings;  ///< results that need a look (non-percolating network, slivers, ...)
};

/// The pipeline. Throws InputError for bad settings, NumericalError for a singular system or a solver
/// that fails.
FlowRun run_flow(const std::vector<blocks::Fracture>& fractures, const Vec3& lo, const Vec3& hi,
                 const FlowSettings& settings, std::uint64_t seed);

/// Bits of the faces that carry a condition under `s` (all six when s.tensor).
std::uint8_t condition_faces(const FlowSettings& s);

}  // namespace talus::flow
