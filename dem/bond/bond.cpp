#include "dem/bond/bond.hpp"

#include <algorithm>

namespace rocklab::dem {

Bond Bond::Make(std::uint32_t i, std::uint32_t j, double ri, double rj, const BondProperties& p) {
  Bond b;
  b.i = i;
  b.j = j;
  b.kn = static_cast<float>(p.normal_stiffness);
  b.ks = static_cast<float>(p.shear_stiffness);
  b.sigma_c = static_cast<float>(p.tensile_strength);
  b.tau_c = static_cast<float>(p.shear_strength);
  b.radius = static_cast<float>(p.radius_multiplier * std::min(ri, rj));
  return b;
}

}  // namespace rocklab::dem
