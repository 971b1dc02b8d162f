// Specimens as sphere packings, and the bonds between neighbours.
//
// HcpDisc / HcpCylinder fill a disc (axis z: diameter in x-y, thickness along z) or a cylinder
// (axis y: diameter in x-z, length along y) with equal spheres on a hexagonal close-packed
// lattice (packing fraction pi / (3 sqrt 2) = 0.7405 in the bulk), keeping the spheres that lie
// wholly inside. BondNeighbours bonds every pair whose gap is at most `interlocking_range`
// times the smaller radius (Potyondy & Cundall's installation gap), with one set of properties.
//
// RandomPacking fills a disc, a cylinder or a block with spheres of radii uniform on
// [r_min, r_max] (r_max / r_min = size_ratio, mean radius as asked) by radius expansion: as many
// spheres as give the target porosity (radii scaled so the solid volume is exactly (1 - n) V) are
// dropped at random centres at half size (in cell order) and grown in the DEM of
// dem/packing_dem.hpp: frictionless springs inside the specimen's walls while the radii grow over
// 200 steps, then relaxed under local damping until the springs' rms overlap is below 0.25 % of
// the mean radius. With a target contact number instead, the radii grow on past the loose
// porosity 0.45 (one layer 0.25) by (1 - g0) in 2,000 steps (g0 the loose porosity's radius
// factor) until the spheres touch that many others on average (a jammed packing; the porosity is
// what it gives). The overlaps left go by shrinking each sphere by half its largest overlap (at
// most 1 % on average, else the target is past jamming, or the specimen is under 4 of its largest
// spheres across: an InputError), so that no locked-in force is left. A disc no thicker than 2
// r_max is one layer: centres on z = 0, porosity by area (1 - sum pi r^2 / (pi R^2)). A porosity
// the relaxation cannot reach is an InputError. The spheres come out ordered by a cell grid
// (neighbours close in memory).
#pragma once

#include <cstdint>
#include <vector>

#include "dem/bond/bond.hpp"
#include "dem/particles.hpp"

namespace rocklab::dem {

Particles HcpDisc(double diameter, double thickness, double radius, double density);
Particles HcpCylinder(double diameter, double length, double radius, double density);

enum class Region { kDisc, kCylinder, kBlock };

struct RandomPackingOptions {
  Region region = Region::kDisc;
  // disc: diameter, thickness (axis z); cylinder: diameter, length (axis y); block: x, y, z.
  Vec3 size;
  double mean_radius = 0.0;  // m
  double size_ratio = 1.0;   // r_max / r_min
  double porosity = 0.4;     // target: 1 - solid volume / specimen volume (area for one layer)
  // > 0: grow instead until this many contacts per sphere (porosity then only sets the count).
  double contact_number = 0.0;
  double density = 2650.0;  // kg/m^3
  std::uint64_t seed = 1;
};

struct PackingReport {
  double porosity = 0.0;      // reached
  double shrink = 1.0;        // mean radius factor that took away the overlaps the DEM stage left
  int steps = 0;              // DEM steps
  double contact_number = 0;  // contacts per sphere at the end of the DEM stage
  bool one_layer = false;
  // Wall time (s) of the DEM's growth and relaxation.
  double growth_s = 0, relaxation_s = 0;
};

Particles RandomPacking(const RandomPackingOptions& options, PackingReport* report = nullptr);

// A bond between every pair whose surfaces are at most interlocking_range x the smaller radius
// apart, and (flat joints) a slit between every further pair up to slit_range x that radius: an
// unbonded joint whose faces start as far apart as the surfaces.
std::vector<Bond> BondNeighbours(const Particles& p, const BondProperties& props,
                                 double interlocking_range, double slit_range = 0.0);

}  // namespace rocklab::dem
