// Specimens as sphere packings, and the bonds between neighbours.
//
// HcpDisc / HcpCylinder fill a disc (axis z: diameter in x-y, thickness along z) or a cylinder
// (axis y: diameter in x-z, length along y) with equal spheres on a hexagonal close-packed
// lattice (packing fraction pi / (3 sqrt 2) = 0.7405 in the bulk), keeping the spheres that lie
// wholly inside. BondNeighbours bonds every pair whose gap is at most `interlocking_range`
// times the smaller radius (Potyondy & Cundall's installation gap), with one set of properties.
#pragma once

#include <vector>

#include "dem/parallel_bond.hpp"
#include "dem/particles.hpp"

namespace rocklab::dem {

Particles HcpDisc(double diameter, double thickness, double radius, double density);
Particles HcpCylinder(double diameter, double length, double radius, double density);

std::vector<Bond> BondNeighbours(const Particles& p, const BondProperties& props, double interlocking_range);

}  // namespace rocklab::dem
