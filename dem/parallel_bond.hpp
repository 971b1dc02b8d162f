// The parallel bond of Potyondy & Cundall (2004), equations (4.4)-(4.6) of the founding thesis.
//
// A bond between spheres i and j is a cylinder of cement of radius R = lambda min(R_i, R_j),
// area A = pi R^2, moments I = pi R^4 / 4 and J = pi R^4 / 2, acting in parallel with the
// particles' contact. Per step, with n the unit normal from i to j, the relative motion at the
// bond centre gives the increments (normal force positive in compression):
//   dFn = kn A dUn,  dFs = -ks A dUs,  dMn = -ks J dtheta_n,  dMs = -kn I dtheta_s,
// dUn the normal approach, dUs the shear displacement, dtheta the relative rotation split
// along and across n. The shear force and bending moment are first carried onto the current
// contact plane (rotated with the normal's change and with the pair's mean spin about it).
// The bond breaks for good when
//   sigma_max = -Fn / A + |Ms| R / I >= sigma_c  (tension, 4.4)  or
//   tau_max = |Fs| / A + |Mn| R / J >= tau_c     (shear, 4.5).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "dem/vec3.hpp"

namespace rocklab::dem {

enum class BreakMode : std::uint8_t { kNone, kTension, kShear };

struct BondProperties {
  double normal_stiffness = 0.0;   // kn, Pa/m (stiffness per area)
  double shear_stiffness = 0.0;    // ks, Pa/m
  double tensile_strength = 0.0;   // sigma_c, Pa
  double shear_strength = 0.0;     // tau_c, Pa
  double radius_multiplier = 1.0;  // lambda
};

struct Bond {
  std::uint32_t i = 0, j = 0;
  double kn = 0, ks = 0, sigma_c = 0, tau_c = 0;
  double radius = 0;      // m, R
  double Area() const { return std::numbers::pi * radius * radius; }                          // A
  double Inertia() const { return 0.25 * std::numbers::pi * radius * radius * radius * radius; }  // I
  double Polar() const { return 2.0 * Inertia(); }                                             // J
  double fn = 0;          // N, compression positive
  Vec3 fs;                // N, shear force on j
  double mn = 0;          // N m, twisting moment on j
  Vec3 ms;                // N m, bending moment on j
  Vec3 normal;            // the unit normal of the last step
  BreakMode broken = BreakMode::kNone;

  // A bond between spheres of radii ri and rj along the unit normal n.
  static Bond Make(std::uint32_t i, std::uint32_t j, double ri, double rj, const Vec3& n, const BondProperties& p);
  // Strain energy held by the bond, J.
  double Energy() const;
  // sigma_max (4.4) and tau_max (4.5) at the present forces, Pa.
  double TensileStress() const { return -fn / Area() + Norm(ms) * radius / Inertia(); }
  double ShearStress() const { return Norm(fs) / Area() + std::abs(mn) * radius / Polar(); }
};

// What one bond does to its two particles in one step.
struct BondLoad {
  Vec3 force_j;   // on j; i gets -force_j
  Vec3 moment_i;  // total moments including the lever arms of force_j
  Vec3 moment_j;
};

struct PairKinematics {
  Vec3 xi, xj, vi, vj, wi, wj;
  double ri = 0, rj = 0;
};

// Advances the bond by one step dt of the pair's motion; returns the loads on the pair (zero
// and the mode set when it breaks in this step).
BondLoad UpdateBond(Bond& b, const PairKinematics& k, double dt);

}  // namespace rocklab::dem
