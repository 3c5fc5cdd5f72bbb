#pragma once
/// The hyperbolic normal closure of a rock joint (Bandis, Lumsden & Barton 1983): the normal stress at closure dv
///   sigma_n = K_ni dv / (1 - dv / V_m)        dv > 0 (closure), else 0 (open)
/// with initial stiffness K_ni [Pa/m] and maximum closure V_m [m], the asymptote. Above dv = kClosureFraction V_m
/// the curve is continued by its tangent, so that a finite stress and stiffness exist for any overlap (an explicit
/// code must never evaluate an infinite stress). Used by BartonBandis and BandisCoulomb.
#include <cmath>

namespace talus::joints {

class HyperbolicClosure {
 public:
  /// Closure fraction dv/V_m beyond which the hyperbola is continued linearly [-].
  static constexpr double kClosureFraction = 0.99;

  /// `initial_normal_stiffness` K_ni [Pa/m] > 0 and `max_closure` V_m [m] > 0 (the laws validate them).
  HyperbolicClosure(double initial_normal_stiffness, double max_closure)
      : kni_(initial_normal_stiffness), vm_(max_closure) {
    const double x = kClosureFraction;
    dv_c_ = x * vm_;
    sigma_c_ = kni_ * dv_c_ / (1.0 - x);
    k_c_ = kni_ / ((1.0 - x) * (1.0 - x));
    energy_c_ = kni_ * vm_ * vm_ * (-x - std::log1p(-x));
  }

  /// Normal stress at closure dv [Pa] (0 for dv <= 0).
  double stress(double dv) const {
    if (dv <= 0.0) return 0.0;
    if (dv <= dv_c_) return kni_ * dv / (1.0 - dv / vm_);
    return sigma_c_ + k_c_ * (dv - dv_c_);
  }
  /// Tangent normal stiffness d sigma_n / d dv at closure dv [Pa/m].
  double tangent(double dv) const {
    if (dv <= 0.0) return kni_;
    if (dv <= dv_c_) {
      const double s = 1.0 - dv / vm_;
      return kni_ / (s * s);
    }
    return k_c_;
  }
  /// Closure at normal stress sigma_n >= 0 [m] (the inverse of stress): dv = sigma / (K_ni + sigma / V_m).
  double closure(double sigma_n) const {
    if (sigma_n <= 0.0) return 0.0;
    if (sigma_n <= sigma_c_) return sigma_n / (kni_ + sigma_n / vm_);
    return dv_c_ + (sigma_n - sigma_c_) / k_c_;
  }
  /// Elastic normal energy per unit area stored at closure dv [J/m^2]: the integral of sigma_n d(dv),
  /// K_ni V_m^2 (-x - ln(1 - x)) with x = dv / V_m on the hyperbola.
  double energy(double dv) const {
    if (dv <= 0.0) return 0.0;
    if (dv <= dv_c_) {
      const double x = dv / vm_;
      return kni_ * vm_ * vm_ * (-x - std::log1p(-x));
    }
    const double e = dv - dv_c_;
    return energy_c_ + sigma_c_ * e + 0.5 * k_c_ * e * e;
  }

 private:
  double kni_, vm_;
  double dv_c_, sigma_c_, k_c_, energy_c_;  // end of the hyperbola and its tangent continuation
};

}  // namespace talus::joints
