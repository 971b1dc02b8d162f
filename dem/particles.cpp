#include "dem/particles.hpp"

#include <numbers>

namespace rocklab::dem {

void Particles::Reserve(std::size_t n) {
  for (auto* v : {&position, &velocity, &angular_velocity, &force, &moment}) v->reserve(n);
  for (auto* v : {&radius, &mass, &inertia}) v->reserve(n);
  grain.reserve(n);
  flags.reserve(n);
}

std::size_t Particles::Add(const Vec3& at, double r, double density) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  position.push_back(at);
  velocity.push_back({});
  angular_velocity.push_back({});
  force.push_back({});
  moment.push_back({});
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  grain.push_back(-1);
  flags.push_back(0);
  return position.size() - 1;
}

}  // namespace rocklab::dem
