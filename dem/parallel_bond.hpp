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
//
// A Bond record is also its pair's contact (the bonded pair is never a separate candidate), so
// one pass computes both, and after a break the record goes on as a plain contact. The
// per-bond properties are single precision (the material's parameters are not known to 7
// digits; the forces and moments are double): 128 bytes a bond.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "dem/contact.hpp"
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
  float kn = 0, ks = 0, sigma_c = 0, tau_c = 0;  // Pa/m, Pa/m, Pa, Pa
  float radius = 0;                              // m, R
  BreakMode broken = BreakMode::kNone;
  bool touching = false;   // the pair's surfaces overlapped in the last step
  bool reported = false;   // the break is in the engine's events
  Vec3 force;              // N, the bond's force on j: Fn n (Fn > 0 in compression) + Fs
  Vec3 couple;             // N m, the bond's moment on j: Mn n + Ms
  Vec3 shear;              // N, the pair's contact shear spring (history)
  Vec3 load;               // N, this step's total force on j (bond and contact)

  double Area() const { return std::numbers::pi * double(radius) * radius; }                   // A
  double Inertia() const { return 0.25 * Area() * double(radius) * radius; }                    // I
  double Polar() const { return 2.0 * Inertia(); }                                              // J
  // The bond's normal force (compression positive) and its parts along the unit normal n.
  double Fn(const Vec3& n) const { return Dot(force, n); }
  Vec3 Fs(const Vec3& n) const { return force - Dot(force, n) * n; }
  double Mn(const Vec3& n) const { return Dot(couple, n); }
  Vec3 Ms(const Vec3& n) const { return couple - Dot(couple, n) * n; }

  // A bond between spheres of radii ri and rj.
  static Bond Make(std::uint32_t i, std::uint32_t j, double ri, double rj, const BondProperties& p);
  // Strain energy held by the bond at normal n, J.
  double Energy(const Vec3& n) const;
  // sigma_max (4.4) and tau_max (4.5) at the present forces, Pa.
  double TensileStress(const Vec3& n) const { return -Fn(n) / Area() + Norm(Ms(n)) * radius / Inertia(); }
  double ShearStress(const Vec3& n) const { return Norm(Fs(n)) / Area() + std::abs(Mn(n)) * radius / Polar(); }
};
static_assert(sizeof(Bond) == 128);

// Advances a bonded pair by dt: the bond (while intact) and, with `contacts`, the pair's contact
// (while its surfaces overlap). Sets `load`, and `broken` in the step the bond breaks (its force
// and couple then stay as they were at the break for the engine to read, and no longer act).
[[gnu::always_inline]] inline void UpdateBondedPair(Bond& b, const PairKinematics& k, const ContactProperties& contact,
                                                    bool contacts, double dt, PairWork& work) {
  const PairFrame f = Frame(k, dt);
  const Vec3& n = f.n;
  const double overlap = k.ri + k.rj - f.dist;
  Vec3 load;
  if (contacts && overlap > 0) {
    load = ContactForce(b.shear, b.touching, f, overlap, k, contact, dt, work);
    b.touching = true;
  } else {
    b.touching = false;
    b.shear = {};
  }
  if (b.broken == BreakMode::kNone) {
    // Split along the old plane, carried onto the new one (turned and projected, so that no
    // error accumulates off it).
    const Vec3 n_old = n - Cross(f.turn, n);
    double fn = Dot(b.force, n_old), mn = Dot(b.couple, n_old);
    Vec3 fs = TurnSmall(b.force - fn * n_old, f.turn), ms = TurnSmall(b.couple - mn * n_old, f.turn);
    fs -= Dot(fs, n) * n;
    ms -= Dot(ms, n) * n;
    // Relative motion of j against i at the bond centre, midway across the gap or overlap.
    const double ai = 0.5 * (f.dist + k.ri - k.rj), aj = f.dist - ai;
    const Vec3 vc = (k.vj - aj * Cross(k.wj, n)) - (k.vi + ai * Cross(k.wi, n));
    const double vn = Dot(vc, n);
    const Vec3 vs = vc - vn * n;
    const Vec3 w = k.wj - k.wi;
    const double wn = Dot(w, n);
    const Vec3 ws = w - wn * n;
    const double r = b.radius, area = std::numbers::pi * r * r, inertia = 0.25 * area * r * r, polar = 2 * inertia;
    fn -= double(b.kn) * area * vn * dt;  // compression positive: pushes j away along n
    fs -= (double(b.ks) * area * dt) * vs;
    mn -= double(b.ks) * polar * wn * dt;
    ms -= (double(b.kn) * inertia * dt) * ws;
    b.force = fn * n + fs;
    b.couple = mn * n + ms;
    // (4.4) and (4.5) without roots: |Ms| R / I >= sigma_c + Fn / A, |Fs| / A >= tau_c - |Mn| R / J.
    const double inv_area = 1.0 / area, arm = 4.0 * inv_area / r;  // R / I = 4 / (pi R^3); R / J = arm / 2
    const double tension = b.sigma_c + fn * inv_area, bend2 = Dot(ms, ms) * arm * arm;
    const double shear = b.tau_c - std::abs(mn) * 0.5 * arm, slide2 = Dot(fs, fs) * inv_area * inv_area;
    if (tension <= 0 || bend2 >= tension * tension) {
      b.broken = BreakMode::kTension;
    } else if (shear <= 0 || slide2 >= shear * shear) {
      b.broken = BreakMode::kShear;
    } else {
      load += b.force;
    }
  }
  b.load = load;
}

}  // namespace rocklab::dem
