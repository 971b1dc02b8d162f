// Particle storage of the bonded-particle DEM: rigid spheres as a structure of arrays, one
// array per quantity, double precision, so the force and integration loops stream through
// exactly the fields they use.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace rocklab::dem {

enum ParticleFlag : std::uint8_t {
  kFixed = 1,  // velocity prescribed (a platen's particle or a clamp): not integrated
};

struct Particles {
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s, at the half step
  std::vector<Vec3> angular_velocity;  // rad/s, at the half step
  std::vector<Vec3> force;             // N, this step's total
  std::vector<Vec3> moment;            // N m
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg
  std::vector<double> inertia;         // kg m^2 (2/5 m R^2)
  std::vector<std::int32_t> grain;     // grain id, -1: none
  std::vector<std::uint8_t> flags;

  std::size_t size() const { return position.size(); }
  // Room for n spheres in every array (a set-up that knows its count holds no slack).
  void Reserve(std::size_t n);
  // Appends a sphere of `radius` and `density` at rest; returns its index.
  std::size_t Add(const Vec3& at, double radius, double density);
};

}  // namespace rocklab::dem
