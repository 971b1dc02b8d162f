// Particle contacts: linear spring-dashpot in normal and shear with Coulomb friction; the shear
// spring is incremental, kept in the contact's history and carried with the contact plane.
//   Fn = kn overlap - cn vn  (>= 0),   Fs += -ks vs dt,  |Fs| <= mu Fn,   plus -cs vs,
// with cn = 2 zeta sqrt(m* kn) and cs = 2 zeta sqrt(m* ks), m* = m_i m_j / (m_i + m_j).
#pragma once

#include <cstdint>

#include "dem/parallel_bond.hpp"
#include "dem/vec3.hpp"

namespace rocklab::dem {

struct ContactProperties {
  double normal_stiffness = 0.0;  // kn, N/m
  double shear_stiffness = 0.0;   // ks, N/m
  double friction = 0.5;          // mu
  double damping_ratio = 0.0;     // zeta, fraction of critical
};

struct Contact {
  std::uint32_t i = 0, j = 0;
  Vec3 fs;          // N, shear spring force on j (history)
  Vec3 normal;      // last step's unit normal
  bool touching = false;
};

struct ContactResult {
  BondLoad load;
  double strain_energy = 0.0;  // J, springs at the end of the step
  double friction_work = 0.0;  // J, dissipated by sliding this step
  double damping_work = 0.0;   // J, dissipated by the dashpots this step
};

// Advances one candidate pair by dt; a pair that does not overlap loses its history.
ContactResult UpdateContact(Contact& c, const PairKinematics& k, double mi, double mj, const ContactProperties& p,
                            double dt);

}  // namespace rocklab::dem
