#pragma once
/// Apertures from the mechanics, the rules with plain inputs (docs/flow.md, "Coupling"). The state of every
/// face pair (flow/block_faces.hpp) comes from its sub-contacts, which app/coupling.cpp reads from the contact
/// model; here it becomes the mechanical and hydraulic aperture of every element, and the fluid pressure of the
/// elements becomes the joint pressure on every face pair.
///
///   std::vector<flow::PairState> s = ...;                    // one per map.pairs entry
///   flow::ElementApertures b = flow::element_apertures(map, disc, s, b0, residual, aperture_settings);
///   tensor.solve(flow::element_transmissivity(b.hydraulic, fluid), fluid);
#include <span>
#include <vector>

#include "flow/block_faces.hpp"
#include "flow/settings.hpp"

namespace talus::flow {

/// One sub-contact as the aperture rule reads it (joints::opening() and the contact's area).
struct SubContactState {
  double area = 0.0;      ///< area the joint law uses [m^2]
  double closure = 0.0;   ///< normal closure the law's stress follows [m] (negative: open)
  double dilation = 0.0;  ///< shear dilation in it [m]
  bool slipping = false;  ///< sliding in the last step
};

/// The mechanical state of one face pair.
struct PairState {
  double closure = 0.0;   ///< [m], negative when the joint is open
  double dilation = 0.0;  ///< [m]
  int sub_contacts = 0;
  int slipping = 0;  ///< sub-contacts sliding
};

/// The state of a pair from its sub-contacts: the area-weighted means of closure and dilation (equal weights when
/// no sub-contact has an area). A pair without sub-contacts (its blocks are apart: an open joint) has closure
/// `in_situ_closure` - `opening`, from the opening of its faces [m] measured on the blocks, so that it keeps b0
/// plus its opening.
PairState pair_state(std::span<const SubContactState> s, double opening, double in_situ_closure);

/// Apertures per element.
struct ElementApertures {
  std::vector<double> mechanical;  ///< b = max(b_res, b0 - closure + dilation) [m]
  std::vector<double> hydraulic;   ///< from `mechanical` by the [flow.aperture] hydraulic rule [m]
  std::vector<double> closure;     ///< the element's weighted closure [m]
  std::vector<double> dilation;    ///< the element's weighted dilation [m]
  /// Elements whose aperture would close below the residual aperture (held at it), their source fractures, and
  /// the largest amount by which one would have gone below [m].
  long at_residual = 0;
  std::vector<FractureId> residual_fractures;
  double residual_excess = 0.0;
};

/// The element rule: an element takes the weighted mean of the closure and dilation of the pairs it lies on
/// (weights: its overlap area with each, or the length of a pipe inside each); its part on no pair counts with
/// closure and dilation 0 (it keeps b0 there). b0 per network fracture (Apertures::mechanical); `residual` b_res [m].
ElementApertures element_apertures(const FaceMap& map, const Discretisation& d, std::span<const PairState> pairs,
                                   std::span<const double> b0, double residual, const ApertureSettings& a);

/// Fluid pressure per element [Pa]: rho g (h - z) averaged over the element's nodes.
std::vector<double> element_pressure(const Discretisation& d, std::span<const double> head, double rho_g);

/// Mean fluid pressure of each pair over its open part [Pa]: the weighted mean of the pressures of the elements on
/// it. A pair no element covers takes the mean over its fracture's elements (graph pipes do not tile a
/// fracture), or `fallback` when its fracture has none.
std::vector<double> pair_pressure(const FaceMap& map, const Discretisation& d, const Network& net,
                                  std::span<const double> element_pressure, double fallback);

}  // namespace talus::flow
