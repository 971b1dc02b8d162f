// A bond: what a packing creates (the pair, its stiffnesses and strengths), what the
// grains and Weibull laws of issue 6 set, and what the engine reports of it under any law
// (dem/bond/law.hpp). The parallel bond (dem/bond/parallel_bond.hpp) reads kn, ks, sigma_c and
// tau_c as its cement's; the flat joint (dem/bond/flat_joint.hpp) as its elements', tau_c their
// cohesion.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/enum_names.hpp"
#include "dem/simd.hpp"
#include "dem/vec3.hpp"

namespace rocklab::dem {

enum class BreakMode : std::uint8_t { kNone, kTension, kShear };
}  // namespace rocklab::dem

template <>
struct rocklab::core::EnumNames<rocklab::dem::BreakMode> {
  static constexpr std::array<std::pair<rocklab::dem::BreakMode, std::string_view>, 3> kValues{
      {{rocklab::dem::BreakMode::kNone, "none"},
       {rocklab::dem::BreakMode::kTension, "tension"},
       {rocklab::dem::BreakMode::kShear, "shear"}}};
};

namespace rocklab::dem {

struct BondProperties {
  double normal_stiffness = 0.0;   // kn, Pa/m (stiffness per area)
  double shear_stiffness = 0.0;    // ks, Pa/m
  double tensile_strength = 0.0;   // sigma_c, Pa
  double shear_strength = 0.0;     // tau_c, Pa
  double radius_multiplier = 1.0;  // lambda
};

// Strain energy held by a bond of radius R with force F and couple C on j at normal n, J:
// (Fn^2 + 4 |Ms|^2 / R^2) / (2 kn A) + (|Fs|^2 + 2 Mn^2 / R^2) / (2 ks A), with I = A R^2 / 4
// and J = 2 I.
// Written for T = double (one bond) and T = Lanes (a block; the engine's sum over its bonds).
template <class T>
[[gnu::always_inline]] inline T BondStrainEnergy(const Vec3T<T>& force, const Vec3T<T>& couple,
                                                 const T& kn, const T& ks, const T& radius,
                                                 const Vec3T<T>& n) {
  const T fn = Dot(force, n), mn = Dot(couple, n), r2 = radius * radius,
          area = std::numbers::pi * r2;
  const Vec3T<T> fs = force - fn * n, ms = couple - mn * n;
  const T zero(0);
  // A lane without stiffness holds nothing (its division is masked, not avoided).
  return Select(kn > zero, 0.5 * (fn * fn + 4.0 * Dot(ms, ms) / r2) / (kn * area), zero) +
         Select(ks > zero, 0.5 * (Dot(fs, fs) + 2.0 * mn * mn / r2) / (ks * area), zero);
}

// One bond as it is installed: what a packing creates and the grains and Weibull laws set (36
// bytes: a 500,000-sphere specimen's 2.3 million of them are held beside the engine's arrays
// while it is made).
struct Bond {
  std::uint32_t i = 0, j = 0;
  float kn = 0, ks = 0, sigma_c = 0, tau_c = 0;  // Pa/m, Pa/m, Pa, Pa
  float radius = 0;                              // m, R
  BreakMode broken = BreakMode::kNone;
  bool slit =
      false;      // installed without a bonded element (flat joint): faces that only press and rub
  float gap = 0;  // m, the surfaces' gap at installation (a slit's faces start that far apart)
  bool touching = false;  // the pair's surfaces overlapped in the last step

  double Area() const { return std::numbers::pi * double(radius) * radius; }  // A
  double Inertia() const { return 0.25 * Area() * double(radius) * radius; }  // I
  double Polar() const { return 2.0 * Inertia(); }                            // J
  // A bond between spheres of radii ri and rj.
  static Bond Make(std::uint32_t i, std::uint32_t j, double ri, double rj, const BondProperties& p);
};

// A bond as the engine reports it under any law: what it was installed as, and what it carries.
struct BondRecord : Bond {
  Vec3 force;   // N, the bond's force on j: Fn n (Fn > 0 in compression) + Fs
  Vec3 couple;  // N m, the bond's moment on j: Mn n + Ms
  Vec3 shear;   // N, the pair's contact shear spring (history)
  Vec3 load;    // N, this step's total force on j (bond and contact)

  // The bond's normal force (compression positive) and its parts along the unit normal n.
  double Fn(const Vec3& n) const { return Dot(force, n); }
  Vec3 Fs(const Vec3& n) const { return force - Dot(force, n) * n; }
  double Mn(const Vec3& n) const { return Dot(couple, n); }
  Vec3 Ms(const Vec3& n) const { return couple - Dot(couple, n) * n; }
  // Strain energy held by the bond at normal n, J.
  double Energy(const Vec3& n) const {
    return BondStrainEnergy<double>(force, couple, kn, ks, radius, n);
  }
  // sigma_max (4.4) and tau_max (4.5) at the present forces, Pa.
  double TensileStress(const Vec3& n) const {
    return -Fn(n) / Area() + Norm(Ms(n)) * radius / Inertia();
  }
  double ShearStress(const Vec3& n) const {
    return Norm(Fs(n)) / Area() + std::abs(Mn(n)) * radius / Polar();
  }
};

}  // namespace rocklab::dem
