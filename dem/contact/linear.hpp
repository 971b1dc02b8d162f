// The linear spring-dashpot contact, the registry's "linear" (dem/contact.hpp):
//   Fn = kn overlap - cn vn  (>= 0),   Fs += -ks vs dt,  |Fs| <= mu Fn,   plus -cs vs,
// with cn = 2 zeta sqrt(m* kn) and cs = 2 zeta sqrt(m* ks), m* = m_i m_j / (m_i + m_j); it holds
// kn overlap^2 / 2 in the normal spring.
#pragma once

#include <cmath>
#include <string_view>
#include <utility>

#include "dem/contact/pair.hpp"

namespace rocklab::dem {

struct LinearContact {
  static constexpr std::string_view kName = "linear";

  // At overlap > 0 between spheres of reduced radius r* (unused: the springs are the scene's).
  template <class T>
  [[gnu::always_inline]] static NormalResponseT<T> Response(const T& overlap,
                                                            const T& /*reduced_radius*/,
                                                            const T& root_mass,
                                                            const ContactProperties& p) {
    NormalResponseT<T> r;
    r.force = p.normal_stiffness * overlap;
    r.shear_stiffness = T(p.shear_stiffness);
    r.shear_compliance = T(p.shear_stiffness > 0 ? 1.0 / p.shear_stiffness : 0.0);
    r.energy = 0.5 * p.normal_stiffness * overlap * overlap;
    r.damped = p.damping_ratio > 0;
    if (r.damped) {
      r.normal_damping = (2 * p.damping_ratio * std::sqrt(p.normal_stiffness)) * root_mass;
      r.shear_damping = (2 * p.damping_ratio * std::sqrt(p.shear_stiffness)) * root_mass;
    }
    return r;
  }
  // The normal and the shear spring of a contact of a sphere of that radius, N/m (the time
  // step's).
  static std::pair<double, double> StepStiffness(const ContactProperties& p, double /*radius*/) {
    return {p.normal_stiffness, p.shear_stiffness};
  }
};

}  // namespace rocklab::dem
