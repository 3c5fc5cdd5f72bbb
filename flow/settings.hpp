#pragma once
/// Plain-data settings of the flow layer, as read from a case's [flow] section by io/read_flow.cpp
/// (keys in docs/cases/flow.md, method in docs/flow.md). Built into runtime objects by flow::build_network,
/// flow::assign_apertures and flow::FlowModel.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace talus::flow {

/// A face of the axis-aligned domain box: x-, x+, y-, y+, z-, z+ (index = 2 axis + (max side ? 1 : 0)).
enum class BoxFace : int { XMin = 0, XMax, YMin, YMax, ZMin, ZMax };
inline constexpr std::array<const char*, 6> kBoxFaceNames = {"x-", "x+", "y-", "y+", "z-", "z+"};

/// A fixed head (or pressure, converted to head) on one domain face; faces without one are no-flow.
struct FaceCondition {
  BoxFace face = BoxFace::XMin;
  std::optional<double> head;      ///< hydraulic head [m]
  std::optional<double> pressure;  ///< fluid pressure [Pa]; head = p / (rho g) + z
};

/// Rules of the network builder for near-degenerate geometry (docs/flow.md, "Network rules").
struct NetworkSettings {
  /// Geometric tolerance relative to the domain diagonal [-]: traces shorter than it are dropped, points
  /// closer to a plane than it lie on it.
  double tolerance = 1e-9;
  int disc_sides = 16;            ///< sides of the polygon that stands for a disc (same area as the disc) [-]
  bool remove_isolated = true;    ///< drop clusters that touch no face with a boundary condition
  bool remove_dead_ends = false;  ///< drop fractures outside the backbone (iterated degree < 2, see docs)
};

/// How each fracture's mechanical aperture is set, and how the hydraulic aperture follows from it.
struct ApertureSettings {
  /// "fracture": the `aperture` key of each joint set / [[fracture]] / [dfn]; "constant": `value`;
  /// "csv": `file` with columns fracture, aperture; "lognormal": `mean`, `sd`; "size": b = a r^m.
  std::string model = "fracture";
  double value = 1e-4;                   ///< constant aperture [m]
  std::string file;                      ///< CSV file of per-fracture apertures (relative to the case file)
  double mean = 1e-4;                    ///< lognormal mean [m]
  double sd = 5e-5;                      ///< lognormal standard deviation [m]
  double coefficient = 1e-4;             ///< size model a [m^(1-m)]
  double exponent = 0.5;                 ///< size model m [-]
  std::string hydraulic = "mechanical";  ///< "mechanical" (b_h = b), "factor" (b_h = f b), "barton"
  double factor = 1.0;                   ///< hydraulic/mechanical ratio for "factor" [-]
  double jrc = 5.0;                      ///< joint roughness coefficient for "barton" [-]
  /// Rows of the CSV file of model "csv", read by io/read_flow.cpp.
  struct Row {
    FractureId fracture = -1;  ///< source fracture id
    double aperture = 0.0;     ///< [m]
    int line = 0;              ///< line in `file`, for messages
  };
  std::vector<Row> rows;
};

/// A DFN study ([flow.study]): the case's [dfn] redrawn at each P32 with `seeds` seeds (case seed, +1, ...).
struct StudySettings {
  bool present = false;
  std::vector<double> p32;  ///< fracture intensities [m^2/m^3]
  int seeds = 5;            ///< realisations per intensity
};

struct FlowSettings {
  bool present = false;                  ///< the case has a [flow] section
  std::string discretisation = "mesh";   ///< "mesh" (conforming triangulation) or "graph"
  std::string graph_edges = "delaunay";  ///< graph pipes per fracture: "delaunay" (neighbours) or "complete"
  double element_size = 0.0;             ///< target mesh edge length [m]; 0 = domain diagonal / 50
  std::string solver = "auto";           ///< "auto", "cg" (CG + incomplete Cholesky) or "cholmod"
  double tolerance = 1e-12;              ///< CG relative residual [-]
  int max_iterations = 0;                ///< CG iteration cap; 0 = 10 n + 1000
  double viscosity = 1e-3;               ///< dynamic viscosity mu [Pa s]
  double density = 1000.0;               ///< fluid density rho [kg/m^3]
  double gravity = 9.81;                 ///< g [m/s^2]
  std::vector<FaceCondition> boundary;   ///< [[flow.boundary]]: fixed heads on domain faces
  bool tensor = false;                   ///< also compute the permeability tensor (three gradients)
  NetworkSettings network;
  ApertureSettings aperture;
  StudySettings study;
};

}  // namespace talus::flow
