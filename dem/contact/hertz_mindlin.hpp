// Hertz-Mindlin contact with Coulomb friction, the registry's "hertz_mindlin" (dem/contact.hpp):
// elastic spheres of one material, Young's modulus E and Poisson's ratio nu (Johnson 1985,
// Contact Mechanics, ch. 4 and 7). With r* = r_i r_j / (r_i + r_j) (a platen: r* = r, the
// platen a half-space of the same material), E* = E / (2 (1 - nu^2)), G* = G / (2 (2 - nu)),
// G = E / (2 (1 + nu)), and a = sqrt(r* overlap) the contact radius:
//   Fn = 4/3 E* sqrt(r*) overlap^(3/2) = 2/3 S_n overlap,    S_n = 2 E* a  (dFn / d overlap),
//   Fs += -S_t vs dt (Mindlin's no-slip stiffness S_t = 8 G* a),  |Fs| <= mu Fn,
// and the normal spring holds 8/15 E* sqrt(r*) overlap^(5/2) = 2/5 Fn overlap.
// Damping by a coefficient of restitution e (Tsuji et al. 1992, in the form LIGGGHTS uses):
//   beta = ln e / sqrt(ln^2 e + pi^2),  c_n = -2 sqrt(5/6) beta sqrt(S_n m*),  c_t likewise with
//   S_t,
// so that e does not depend on the impact speed (e = 1: none).
// The time step takes the stiffness at an overlap of kReferenceOverlap of the radius: a Hertz
// contact stiffens as it closes, and rock grains in a quasi-static test press far less.
#pragma once

#include <cmath>
#include <numbers>
#include <string_view>
#include <utility>

#include "dem/contact/pair.hpp"

namespace rocklab::dem {

struct HertzMindlinContact {
  static constexpr std::string_view kName = "hertz_mindlin";
  static constexpr double kReferenceOverlap = 0.02;

  static double EffectiveModulus(const ContactProperties& p) {
    return p.youngs_modulus / (2 * (1 - p.poisson_ratio * p.poisson_ratio));
  }
  static double EffectiveShearModulus(const ContactProperties& p) {
    return p.youngs_modulus / (2 * (1 + p.poisson_ratio)) / (2 * (2 - p.poisson_ratio));
  }
  // 2 sqrt(5/6) beta (<= 0), the damping's factor.
  static double DampingFactor(const ContactProperties& p) {
    if (!(p.restitution < 1)) return 0.0;
    const double l = std::log(p.restitution);
    return 2 * std::sqrt(5.0 / 6.0) * l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
  }

  template <class T>
  [[gnu::always_inline]] static NormalResponseT<T> Response(const T& overlap,
                                                            const T& reduced_radius,
                                                            const T& root_mass,
                                                            const ContactProperties& p) {
    NormalResponseT<T> r;
    const T a = Sqrt(reduced_radius * overlap);
    const T sn = (2 * EffectiveModulus(p)) * a, st = (8 * EffectiveShearModulus(p)) * a;
    r.force = (2.0 / 3.0) * sn * overlap;
    r.shear_stiffness = st;
    r.shear_compliance = Select(st > 0, 1.0 / Select(st > 0, st, T(1)), T(0));
    r.energy = 0.4 * r.force * overlap;
    const double beta = DampingFactor(p);
    r.damped = beta < 0;
    if (r.damped) {
      r.normal_damping = -beta * Sqrt(sn) * root_mass;
      r.shear_damping = -beta * Sqrt(st) * root_mass;
    }
    return r;
  }
  // The normal and the shear spring of a contact of a sphere of that radius, N/m: a platen
  // (r* = r) at the reference overlap.
  static std::pair<double, double> StepStiffness(const ContactProperties& p, double radius) {
    const double a = std::sqrt(radius * kReferenceOverlap * radius);
    const double sn = 2 * EffectiveModulus(p) * a, st = 8 * EffectiveShearModulus(p) * a;
    return {sn, st};
  }
};

}  // namespace rocklab::dem
