#pragma once
/// Key-block analysis inputs ([keyblock] and its sub-tables). Owned by keyblock/; read by
/// io/read_keyblock.cpp; every key is documented in docs/cases/keyblock.md. The joints themselves
/// (orientation, friction angle, cohesion) come from [[joint_set]] and [joint].
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace talus::keyblock {

/// [keyblock.slope]: slope face, upper face, slide planes, tension crack (see SlopeGeometry).
struct SlopeSettings {
  double face_dip = 60.0;                ///< [deg]
  double face_dip_direction = 0.0;       ///< [deg]
  double upper_dip = 0.0;                ///< [deg]
  double upper_dip_direction = 0.0;      ///< [deg]
  double height = 10.0;                  ///< toe to crest [m]
  double max_trace_length = 0.0;         ///< longest upper-face trace; 0 = no limit [m]
  std::vector<int> joint_sets = {0, 1};  ///< slide planes: one (planar) or two (wedge) joint-set indices
  int basal_joint_set = -1;              ///< optional basal plane (joint-set index), -1 = none
  bool tension_crack = false;            ///< a [keyblock.slope.tension_crack] table was given
  double crack_dip = 90.0;               ///< [deg]
  double crack_dip_direction = 0.0;      ///< [deg]
  double crack_distance = 0.0;           ///< behind the crest, horizontally [m]
  double width = 1.0;                    ///< planar slide width between lateral releases [m]
  /// Hoek & Bray's inputs instead of `height` / crack `distance` (keyblock::SlopeGeometry).
  std::optional<double> height_plane1;          ///< H1: crest height above the toe where plane 1 meets it [m]
  std::optional<double> crack_distance_plane1;  ///< L: crack trace from the crest along plane 1's trace [m]
};

/// [keyblock.tunnel]: axis and convex cross-section.
struct TunnelSettings {
  double trend = 0.0;   ///< [deg]
  double plunge = 0.0;  ///< [deg]
  /// Cross-section vertices (u, v) [m], u to the right looking along the axis, v up.
  std::vector<std::array<double, 2>> section;
};

/// [keyblock.water]
struct WaterSettings {
  std::string model = "none";         ///< "none", "water_table", "tension_crack", "face_pressure", "saturated_wedge"
  double unit_weight = 9810.0;        ///< [N/m^3]
  double level = 0.0;                 ///< water table elevation [m]
  double crack_depth = 0.0;           ///< water depth in the tension crack [m]
  std::vector<double> face_pressure;  ///< per joint set [Pa]
};

/// [[keyblock.bolt]]: a force on the blocks of one free surface (or all).
struct BoltSettings {
  double trend = 0.0;     ///< direction of the force on the block [deg]
  double plunge = -90.0;  ///< [deg], negative = upward
  double capacity = 0.0;  ///< [N]
  std::string surface;    ///< free surface name ("" = every block)
  bool passive = true;    ///< "passive" (adds to the resisting side) or "active" (part of the active force)
};

/// [keyblock.screen]: finite-block screen of a cut model.
struct ScreenOptions {
  double fs_threshold = 1.5;       ///< [-]
  std::vector<Vec3> free_normals;  ///< extra outward normals of free Domain faces
};

struct KeyblockSettings {
  bool present = false;                 ///< the case has a [keyblock] section
  std::string mode = "slope";           ///< "slope" or "tunnel"
  std::optional<double> unit_weight;    ///< rock unit weight [N/m^3]; unset = [rock] density * |gravity|
  double seismic_coefficient = 0.0;     ///< [-]
  std::optional<double> seismic_trend;  ///< [deg]; unset = slope face dip direction (slope), required otherwise
  double seismic_plunge = 0.0;          ///< [deg]
  SlopeSettings slope;
  TunnelSettings tunnel;
  WaterSettings water;
  std::vector<BoltSettings> bolts;
  ScreenOptions screen;
};

}  // namespace talus::keyblock
