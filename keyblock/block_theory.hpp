#pragma once
/// Goodman–Shi block theory on infinite planes: joint pyramids, finiteness and removability (Shi's
/// theorem), the mode of a removable block under a resultant active force (vector analysis), and the
/// factor of safety by limit equilibrium. Also the loads on an actual block (weight, seismic, bolts,
/// water pressure on its faces) and their evaluation. See docs/keyblock.md.
///
/// References: R. E. Goodman and G.-H. Shi, Block Theory and its Application to Rock Engineering,
/// Prentice-Hall 1985 (chapters 5-8); E. Hoek and J. Bray, Rock Slope Engineering, 3rd ed. 1981.
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace talus::keyblock {

/// A joint plane as block theory sees it: orientation and strength.
struct JointPlane {
  Vec3 normal = Vec3::UnitZ();   ///< upward unit normal (z >= 0; horizontal normals: any sign)
  double friction_angle = 30.0;  ///< [deg]
  double cohesion = 0.0;         ///< [Pa]
  int joint_set = -1;            ///< index of the case's [[joint_set]] it came from, -1 if none
};

/// Modes of a block, named as in summary.json. Toppling: the block would not slide (FS >= 1) but the
/// active force's line of action misses its base, so it rotates about a base edge; SlidingToppling: it
/// slides and topples (the two failure regions of Hoek & Bray's chart for a block on a plane).
enum class Mode {
  Falling,
  Lifting,
  SlidingOnePlane,
  SlidingTwoPlanes,
  Stable,
  NotRemovable,
  Toppling,
  SlidingToppling
};
const char* mode_name(Mode m);

/// A face of a block that bears on the rock (a contact), for the limit-equilibrium analysis.
struct ContactFace {
  Vec3 inward = Vec3::UnitZ();  ///< unit normal pointing into the block: the direction of the reaction
  double tan_friction = 0.0;    ///< tan(friction angle) [-]
  double cohesion_force = 0.0;  ///< cohesion times face area [N] (0 in the infinite-plane analysis)
};

/// Result of the vector analysis of one block under the resultant active force.
struct Equilibrium {
  Mode mode = Mode::Stable;
  std::vector<int> sliding_faces;       ///< indices of the contact faces the block slides on (0, 1 or 2)
  std::vector<double> normal_reaction;  ///< effective normal reaction on each sliding face [N or per unit]
  Vec3 direction = Vec3::Zero();        ///< unit direction of motion; zero when stable or not removable
  double driving = 0.0;                 ///< active force along `direction` [N]
  double resisting = 0.0;               ///< friction + cohesion along the faces [N]
  /// resisting / driving; 0 for a falling/lifting block without passive support, +infinity when stable.
  /// With passive support (Unwedge's convention) the passive force adds to the resisting side: a falling
  /// block held by a passive force T along its path has FS = T / W.
  double fs = std::numeric_limits<double>::infinity();
  /// Toppling check (evaluate_block, a block bearing on one plane): the ratio of the restoring to the
  /// overturning moment of the active force about the base edge it tips over, (b/h) / tan(psi) for a
  /// b x h block on a plane of dip psi; NaN where it does not apply. toppling = fs_toppling < 1 with the
  /// rotation free of the other contact faces.
  double fs_toppling = std::numeric_limits<double>::quiet_NaN();
  bool toppling = false;
};

/// Goodman–Shi vector analysis of a removable block with contact faces `faces` under the resultant
/// active force `active` (weight, seismic, active bolts and water forces together): the block lifts off
/// every face (falling or lifting), slides on one face, slides on two faces along their intersection, or is
/// pushed into its socket (stable). Friction and cohesion then give FS = resisting / driving. The resultant
/// `passive` force (passive bolts) does not decide the mode; as in Unwedge it adds to the resisting side:
/// its component against the motion, and its normal components on the sliding faces times tan(phi)
/// (Rocscience Unwedge and SWedge theory manuals, "active and passive forces").
Equilibrium limit_equilibrium(std::span<const ContactFace> faces, const Vec3& active,
                              const Vec3& passive = Vec3::Zero());

/// A free surface of the excavation, through the origin for the infinite-plane analysis.
struct FreeSurface {
  std::string name;
  /// Outward unit normals (out of the rock) of the free planes; the excavation pyramid (rock side) is
  /// their intersection {x : o . x <= 0 for all o}: one plane, or two for a slope face with its crest.
  std::vector<Vec3> outward;
  /// For a tunnel perimeter: the unit axis; then `outward` is ignored and Shi's theorem for a tunnel
  /// applies (removable iff the joint pyramid is pointed and contains neither +axis nor -axis).
  bool tunnel = false;
  Vec3 axis = Vec3::Zero();
  /// Planar slide between frictionless lateral releases: the unit normal of the releases (zero = none).
  /// Motion is then confined to the plane release . x = 0 (Hoek & Bray's slice of unit width), so
  /// emptiness and finiteness are decided within that plane and the releases are frictionless contacts.
  Vec3 release = Vec3::Zero();
};

/// Joint pyramid of one code over a set of planes.
struct Pyramid {
  std::string code;         ///< digit i: '0' upper half-space of plane i, '1' lower
  bool empty = true;        ///< no interior
  bool finite = false;      ///< gives a finite block on the free surface (JP ∩ EP = {0})
  bool removable = false;   ///< non-empty and finite (Shi's theorem)
  Equilibrium equilibrium;  ///< infinite-plane analysis (friction only, unit active force)
};

/// Inward normals of the pyramid faces: s_i n_i with s_i = +1 for digit 0 and -1 for digit 1.
std::vector<Vec3> pyramid_normals(std::span<const JointPlane> planes, const std::string& code);
/// Every code of `planes` in lexicographic order ("000", "001", ...). At most 12 planes.
std::vector<std::string> all_codes(std::size_t planes);
/// Emptiness, finiteness, removability and, if removable, the infinite-plane equilibrium under the
/// active force direction `active` (friction only, no cohesion: FS depends on directions alone).
Pyramid analyze_pyramid(std::span<const JointPlane> planes, const std::string& code, const FreeSurface& surface,
                        const Vec3& active);
std::vector<Pyramid> analyze_pyramids(std::span<const JointPlane> planes, const FreeSurface& surface,
                                      const Vec3& active);

// ---------------------------------------------------------------------------------------------------
// Loads on an actual block

/// A bolt or anchor: a force applied to the block.
struct Bolt {
  Vec3 direction = Vec3::UnitZ();  ///< unit direction of the force on the block
  double capacity = 0.0;           ///< force [N]
  std::string surface;             ///< free surface whose blocks it holds ("" = every block)
  /// Passive (a grouted bolt that takes load as the block moves): its force adds to the resisting side of
  /// the FS. Active (a tensioned anchor): its force is part of the active force (Goodman & Shi).
  bool passive = true;
};

enum class WaterModel {
  None,
  /// p = gamma_w max(0, level - z) on joint faces and on the tension crack (a horizontal water table).
  WaterTable,
  /// Hoek & Bray: the tension crack holds water to depth `crack_depth` above its lowest point
  /// (hydrostatic there); on the joint faces the pressure falls linearly with elevation from
  /// gamma_w crack_depth at the crack's lowest point to zero at the block's lowest point (the toe).
  TensionCrack,
  /// A uniform pressure on each joint plane's faces (`face_pressure[i]` for plane i) [Pa].
  FacePressure,
  /// Hoek & Bray's saturated wedge: on each of the two wedge planes the pressure is zero on the face's
  /// outcrop traces and rises linearly to gamma_w h / 2 at the midpoint of the line of intersection, h the
  /// height between its ends (each face then carries gamma_w h A / 6). Needs a wedge without a tension crack.
  SaturatedWedge,
};

struct Water {
  WaterModel model = WaterModel::None;
  double unit_weight = 9810.0;        ///< gamma_w [N/m^3]
  double level = 0.0;                 ///< water table elevation (WaterTable) [m]
  double crack_depth = 0.0;           ///< depth of water in the tension crack (TensionCrack) [m]
  std::vector<double> face_pressure;  ///< per joint plane (FacePressure) [Pa]
};

struct Loads {
  double unit_weight = 2600.0 * 9.81;      ///< rock unit weight [N/m^3]
  Vec3 down = -Vec3::UnitZ();              ///< unit direction of gravity
  double seismic_coefficient = 0.0;        ///< pseudo-static seismic force / weight [-]
  Vec3 seismic_direction = Vec3::UnitX();  ///< unit direction of the seismic force
  std::vector<Bolt> bolts;                 ///< evaluate_block applies all of them (callers filter by surface)
  Water water;
};

/// Unit active force per unit weight: gravity plus the seismic coefficient (no bolts, no water).
Vec3 unit_active_direction(const Loads& loads);

/// What a face of an actual block is.
enum class FaceRole : std::int8_t {
  Joint,     ///< on joint plane `plane`: a contact with that plane's strength
  Free,      ///< on a free surface (slope face, upper face, excavation): no contact, no water
  Crack,     ///< on a tension crack: open (no contact), carries the crack water
  Boundary,  ///< a frictionless lateral release (planar slide of unit width): a contact with no strength, no water
};

struct BlockFace {
  std::vector<Vec3> polygon;  ///< vertices in order [m]
  Vec3 outward = Vec3::UnitZ();
  FaceRole role = FaceRole::Free;
  int plane = -1;  ///< index of the JointPlane for Joint faces
};

/// Forces on and equilibrium of an actual block.
struct BlockLoads {
  double volume = 0.0;              ///< [m^3]
  double weight = 0.0;              ///< [N]
  std::vector<double> joint_area;   ///< per joint plane: area of the block's faces on it [m^2]
  std::vector<double> water_force;  ///< per joint plane: resultant water force on it [N]
  double crack_water_force = 0.0;   ///< [N]
  Vec3 active = Vec3::Zero();       ///< resultant active force incl. water [N]
  Vec3 passive = Vec3::Zero();      ///< resultant of the passive bolts [N]
  std::vector<int> contact_plane;   ///< plane index of each contact face given to limit_equilibrium
  Equilibrium equilibrium;
};

/// Weight, seismic force, bolts and water (per `loads.water`) on the block bounded by `faces` with
/// volume `volume`, then its limit equilibrium on its joint faces with strengths from `planes`.
BlockLoads evaluate_block(std::span<const BlockFace> faces, double volume, std::span<const JointPlane> planes,
                          const Loads& loads);

}  // namespace talus::keyblock
