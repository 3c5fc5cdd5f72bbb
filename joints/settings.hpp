#pragma once
/// Joint properties from [joint] (defaults for every joint set; per-set overrides live in
/// blocks::JointSetSettings::strength). Owned by joints/; read by io/read_mechanics.cpp.
/// Plain data in case units (angles in degrees); joints::make_joint_law() validates and converts.
/// Every key is documented in docs/cases/joints.md (unit, default, range).
#include <optional>
#include <string>

namespace talus::joints {

struct JointSettings {
  /// Law of the rock joints: "coulomb" (LinearCoulomb), "barton_bandis", "continuously_yielding",
  /// "bandis_coulomb" (BandisCoulomb).
  std::string model = "coulomb";

  // --- shared by the rock joint laws ---
  double normal_stiffness = 1e10;  ///< kn [Pa/m] (coulomb; CY: stiffness at zero normal stress k_n0)
  double shear_stiffness = 1e9;    ///< ks [Pa/m] (coulomb, barton_bandis; CY: k_s0)
  double friction_angle = 30.0;    ///< [deg] (coulomb: peak phi; barton_bandis: phi_r; CY: basic phi)
  double cohesion = 0.0;           ///< [Pa] (coulomb)
  double tensile_strength = 0.0;   ///< [Pa] (coulomb)

  // --- coulomb: residual strength and dilation ---
  std::optional<double> residual_friction_angle;  ///< [deg]; unset = friction_angle
  double residual_cohesion = 0.0;                 ///< [Pa], <= cohesion
  double residual_tensile_strength = 0.0;         ///< [Pa], <= tensile_strength
  double dilation_angle = 0.0;                    ///< [deg]
  double dilation_limit = 0.0;                    ///< shear displacement where dilation stops [m]; 0 = none

  // --- barton_bandis ---
  double bb_initial_normal_stiffness = 1e10;  ///< K_ni [Pa/m]
  double bb_max_closure = 1e-3;               ///< V_m [m]
  double jrc = 10.0;                          ///< JRC [-]
  double jcs = 100e6;                         ///< JCS [Pa]
  std::optional<double> residual_jrc;         ///< JRC after the peak [-]; unset = jrc
  double max_friction_angle = 70.0;           ///< cap of phi_r + JRC log10(JCS/sigma_n) [deg]

  // --- continuously_yielding ---
  double cy_normal_coefficient = 1e8;    ///< a_n [Pa^(1-e_n)/m]
  double cy_normal_exponent = 0.0;       ///< e_n [-]
  double cy_shear_coefficient = 1e7;     ///< a_s [Pa^(1-e_s)/m]
  double cy_shear_exponent = 0.0;        ///< e_s [-]
  double initial_friction_angle = 40.0;  ///< phi_m0 [deg]
  double roughness = 1e-3;               ///< R [m]

  // --- rock bridges (faces where the joint set's persistence < 1) ---
  std::optional<double> bridge_normal_stiffness;  ///< [Pa/m]; unset = normal_stiffness
  std::optional<double> bridge_shear_stiffness;   ///< [Pa/m]; unset = shear_stiffness
  double bridge_tensile_strength = 5e6;           ///< [Pa]
  double bridge_cohesion = 10e6;                  ///< [Pa]
  double bridge_friction_angle = 45.0;            ///< [deg]

  // --- point-like contacts (vertex-face, edge-edge, ...) ---
  double point_contact_area_fraction = 0.1;  ///< A_eq = fraction * min(V_A, V_B)^(2/3) [-]

  // --- sphere-DEM mode ---
  /// "linear" (LinearSpringDashpot) or "hertz_mindlin".
  std::string sphere_model = "linear";
  double young_modulus = 1e9;          ///< E [Pa]
  double poisson_ratio = 0.25;         ///< nu [-] (hertz_mindlin)
  double shear_stiffness_ratio = 0.3;  ///< ks/kn [-] (linear)
  double restitution = 1.0;            ///< coefficient of restitution [-]
};

}  // namespace talus::joints
