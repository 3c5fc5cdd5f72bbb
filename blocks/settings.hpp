#pragma once
/// Plain-data description of the rock volume and its fractures, as read from a case file
/// ([domain], [[joint_set]], [[fracture]], [dfn], [cut]). Built into a Model by blocks::cut().
/// Owned by blocks/; the case reader for these sections is io/read_blocks.cpp. Every key is documented
/// in docs/cases/blocks.md; the geometric model in docs/blocks.md.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace talus::blocks {

/// Per-joint-set strength/stiffness overrides of [joint] (unset = use [joint]).
struct JointStrengthOverride {
  std::optional<double> normal_stiffness;  ///< [Pa/m]
  std::optional<double> shear_stiffness;   ///< [Pa/m]
  std::optional<double> friction_angle;    ///< [deg]
  std::optional<double> cohesion;          ///< [Pa]
  std::optional<double> tensile_strength;  ///< [Pa]
};

/// Distribution of the gaps between successive planes of a joint set, along its mean normal.
enum class SpacingDistribution { Constant, Exponential, Lognormal };

struct JointSetSettings {
  double dip = 0.0;            ///< [deg]
  double dip_direction = 0.0;  ///< [deg], clockwise from North
  double spacing = 1.0;        ///< mean spacing [m]
  SpacingDistribution spacing_distribution = SpacingDistribution::Constant;
  double spacing_sd = 0.0;     ///< standard deviation of the gaps for Lognormal; 0 = spacing / 2 [m]
  Vec3 origin = Vec3::Zero();  ///< a point on one plane of the set [m]
  double persistence = 1.0;    ///< fraction of each plane that is real fracture [-], (0, 1]
  /// Side of the square cells of the persistence model (one fracture patch per cell); 0 = spacing [m].
  double patch_size = 0.0;
  double fisher_k = 0.0;   ///< Fisher concentration; 0 = no scatter [-]
  double aperture = 1e-4;  ///< hydraulic aperture at zero stress [m]
  JointStrengthOverride strength;
};

/// One explicit fracture: a disc (center, radius, dip, dip_direction) or a planar convex polygon.
struct FractureSettings {
  Vec3 center = Vec3::Zero();  ///< [m]
  double radius = 1.0;         ///< disc radius [m]; infinity = a persistent plane through `center`
  double dip = 0.0;            ///< [deg]
  double dip_direction = 0.0;  ///< [deg]
  double aperture = 1e-4;      ///< [m]
  /// Vertices of a planar convex polygon [m]; when not empty it defines the fracture instead of the disc.
  std::vector<Vec3> polygon;
};

/// Stochastic DFN of discs: Poisson centres in `region`, count set by the P32 intensity.
enum class RadiusDistribution { PowerLaw, Lognormal };
struct DfnSettings {
  double p32 = 0.0;  ///< fracture area per unit volume [m^2/m^3]; 0 = no DFN
  RadiusDistribution radius_distribution = RadiusDistribution::PowerLaw;
  double radius_min = 1.0;     ///< power law: smallest radius [m]
  double radius_max = 10.0;    ///< power law: largest radius [m]
  double exponent = 2.5;       ///< power law: density ∝ r^-exponent, exponent > 1 [-]
  double radius_mean = 2.0;    ///< lognormal: mean radius [m]
  double radius_sd = 1.0;      ///< lognormal: standard deviation of the radius [m]
  double dip = 0.0;            ///< mean orientation [deg]
  double dip_direction = 0.0;  ///< [deg]
  double fisher_k = 0.0;       ///< Fisher concentration; 0 = isotropic (uniform) orientations [-]
  double aperture = 1e-4;      ///< [m]
  /// Box the centres are drawn in; empty (min > max) = the domain bounding box [m].
  Vec3 region_min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 region_max = Vec3::Constant(-std::numeric_limits<double>::infinity());
};

/// Cross-section of a straight tunnel; the tunnel is the prism of that section along its axis,
/// through the whole domain.
enum class TunnelShape { Circle, Horseshoe, Rectangle };
struct TunnelSettings {
  TunnelShape shape = TunnelShape::Circle;
  Vec3 center = Vec3::Zero();  ///< a point on the axis [m] (circle/arch centre; rectangle centre)
  double trend = 0.0;          ///< axis trend [deg], clockwise from North
  double plunge = 0.0;         ///< axis plunge [deg], down from horizontal
  double radius = 1.0;         ///< circle radius; horseshoe arch radius [m]
  int sides = 16;              ///< sides of the polygon approximating the circle or the arch (>= 3)
  double width = 2.0;          ///< rectangle width [m]
  double height = 2.0;         ///< rectangle height; horseshoe: wall height below the arch centre [m]
};

/// The intact rock volume before fractures and excavation.
struct DomainSettings {
  std::string type = "box";  ///< "box", "slope", "prism" or "tunnel" (a box with a tunnel)
  Vec3 min = Vec3::Zero();   ///< box corner [m] (box, slope, tunnel)
  Vec3 max = Vec3::Ones();   ///< box corner [m]
  // slope: rock = box below the slope-face plane and below the upper-face plane (air side removed);
  // with a toe, the air in front of the face is only above the toe elevation.
  double face_dip = 60.0;            ///< slope-face dip [deg]
  double face_dip_direction = 0.0;   ///< slope-face dip direction (the direction it faces) [deg]
  Vec3 face_point = Vec3::Zero();    ///< a point on the slope face [m]
  double upper_dip = 0.0;            ///< upper face (crest) dip [deg]
  double upper_dip_direction = 0.0;  ///< [deg]
  Vec3 upper_point = Vec3::Zero();   ///< a point on the upper face [m]
  double toe_elevation = -std::numeric_limits<double>::infinity();  ///< toe floor z [m]; -inf = no toe
  // prism: a planar (possibly non-convex) simple polygon swept by `extrusion`.
  std::vector<Vec3> section;             ///< cross-section vertices, in order [m]
  Vec3 extrusion = Vec3::UnitY();        ///< sweep vector (its length is the prism length) [m]
  std::optional<TunnelSettings> tunnel;  ///< excavation (type "tunnel")
};

/// What to do with a block below `min_volume` or above `max_aspect` produced by a cut.
enum class SliverAction {
  Uncut,   ///< skip the cut that made the sliver (the block stays whole: convex by construction)
  Report,  ///< keep it and count it in CutStatistics::slivers_reported / sliver_blocks
};

struct CutSettings {
  double tolerance = 1e-9;   ///< geometric tolerance relative to the domain diagonal [-]
  double min_volume = 1e-9;  ///< sliver volume threshold relative to the intact volume [-]
  double max_aspect = 1e3;   ///< sliver aspect-ratio threshold (Polyhedron::aspect_ratio) [-]
  SliverAction sliver_action = SliverAction::Uncut;
  /// Refuse to cut when the joint sets would make more blocks than this (about 1 kB of memory each) [-].
  double max_blocks = 5e6;
};

struct ModelSettings {
  DomainSettings domain;
  std::vector<JointSetSettings> joint_sets;
  std::vector<FractureSettings> fractures;
  std::vector<DfnSettings> dfn;
  CutSettings cut;
};

}  // namespace talus::blocks
