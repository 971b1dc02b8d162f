// Particle contacts: linear spring-dashpot in normal and shear with Coulomb friction; the shear
// spring is incremental, kept in the contact's history and carried with the contact plane.
//   Fn = kn overlap - cn vn  (>= 0),   Fs += -ks vs dt,  |Fs| <= mu Fn,   plus -cs vs,
// with cn = 2 zeta sqrt(m* kn) and cs = 2 zeta sqrt(m* ks), m* = m_i m_j / (m_i + m_j).
//
// The pair laws are inline: the engine runs them once per pair and step, each pair writing
// only its own record (the particles gather the loads afterwards in a fixed order).
#pragma once

#include <cmath>
#include <cstdint>

#include "dem/vec3.hpp"

namespace rocklab::dem {

struct ContactProperties {
  double normal_stiffness = 0.0;  // kn, N/m
  double shear_stiffness = 0.0;   // ks, N/m
  double friction = 0.5;          // mu
  double damping_ratio = 0.0;     // zeta, fraction of critical
};

// A candidate pair that no bond joins. A bonded pair's contact lives in its Bond.
struct Contact {
  std::uint32_t i = 0, j = 0;
  Vec3 shear;            // N, shear spring force on j (history)
  Vec3 load;             // N, this step's force on j
  bool touching = false;
};

// What a pair law needs of its two particles.
struct PairKinematics {
  Vec3 xi, xj, vi, vj, wi, wj;
  double ri = 0, rj = 0, mi = 0, mj = 0;
};

// Energy a pair holds and dissipates in a step, J.
struct PairWork {
  double strain = 0.0, friction = 0.0, damping = 0.0;
};

// The line of centres of a pair: unit normal i to j, distance, and the turn of the normal in the
// last step, dt (n x (vj - vi)) / dist plus the pair's mean spin about n: the small rotation that
// carries the pair's springs onto the present plane (first order; the angles per step are below
// 1e-4 rad). The positions moved by dt v in the last step, so the old normal is the line of
// x - dt v, whose turn this is to first order.
struct PairFrame {
  Vec3 n, turn;
  double dist = 0;
};

[[gnu::always_inline]] inline PairFrame Frame(const PairKinematics& k, double dt) {
  PairFrame f;
  const Vec3 d = k.xj - k.xi;
  f.dist = Norm(d);
  const double inv = 1.0 / f.dist;
  f.n = inv * d;
  f.turn = (dt * inv) * Cross(f.n, k.vj - k.vi) + (0.5 * Dot(k.wi + k.wj, f.n) * dt) * f.n;
  return f;
}

// The contact law at a pair whose surfaces overlap by `overlap` > 0; `touching` says whether
// they did in the last step (else the shear spring starts from zero). Returns the force on j.
[[gnu::always_inline]] inline Vec3 ContactForce(Vec3& shear, bool touching, const PairFrame& f, double overlap, const PairKinematics& k,
                         const ContactProperties& p, double dt, PairWork& work) {
  const Vec3& n = f.n;
  if (touching) {
    shear = TurnSmall(shear, f.turn);
    shear -= Dot(shear, n) * n;
  } else {
    shear = {};
  }
  // Contact point: on the line of centres, in the middle of the overlap.
  const double ai = k.ri - 0.5 * overlap, aj = k.rj - 0.5 * overlap;
  const Vec3 vc = (k.vj - aj * Cross(k.wj, n)) - (k.vi + ai * Cross(k.wi, n));
  const double vn = Dot(vc, n);
  const Vec3 vs = vc - vn * n;
  double fn = p.normal_stiffness * overlap;
  Vec3 dashpot;
  if (p.damping_ratio > 0) {
    const double meff = k.mi * k.mj / (k.mi + k.mj);
    const double cn = 2 * p.damping_ratio * std::sqrt(meff * p.normal_stiffness);
    const double cs = 2 * p.damping_ratio * std::sqrt(meff * p.shear_stiffness);
    fn -= cn * vn;
    dashpot = -cs * vs;
    work.damping += (cn * vn * vn + cs * Dot(vs, vs)) * dt;
  }
  if (fn < 0) fn = 0;
  shear -= (p.shear_stiffness * dt) * vs;
  const double limit = p.friction * fn;
  const double norm2 = Dot(shear, shear);
  if (norm2 > limit * limit) {
    // Sliding: the spring gives way to the Coulomb limit; the excess spring stretch slips.
    const double norm = std::sqrt(norm2);
    if (p.shear_stiffness > 0) work.friction += limit * (norm - limit) / p.shear_stiffness;
    shear = (limit / norm) * shear;
  }
  work.strain += 0.5 * p.normal_stiffness * overlap * overlap +
                 (p.shear_stiffness > 0 ? 0.5 * Dot(shear, shear) / p.shear_stiffness : 0.0);
  return fn * n + shear + dashpot;
}

// Advances a candidate pair by dt; a pair that does not overlap loses its history.
[[gnu::always_inline]] inline void UpdateContact(Contact& c, const PairKinematics& k, const ContactProperties& p, double dt, PairWork& work) {
  const Vec3 d = k.xj - k.xi;
  const double reach = k.ri + k.rj, d2 = Dot(d, d);
  if (d2 >= reach * reach || d2 <= 0.0) {
    c.touching = false;
    c.shear = {};
    c.load = {};
    return;
  }
  const PairFrame f = Frame(k, dt);
  c.load = ContactForce(c.shear, c.touching, f, reach - f.dist, k, p, dt, work);
  c.touching = true;
}

}  // namespace rocklab::dem
