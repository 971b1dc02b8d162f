// Heterogeneous rock: Weibull-distributed grain properties, random ellipsoidal grains and the
// grain cement of the founding thesis (DESIGN.md, equations 4.7-4.9).
//
// DrawGrains partitions a packing into grains, as the thesis' steps:
//   1. a parent: a random particle not yet in a grain; the grain's mean bond properties (normal
//      and shear stiffness, tensile and shear strength), each drawn from its Weibull law (4.7),
//      f(eta) = (m / eta0) (eta / eta0)^(m - 1) exp(-(eta / eta0)^m), by inverse transform;
//   2. an ellipsoid centred on the parent with radii R_x, R_y, R_z ~ U(R_min, R_max) per axis
//      (4.8), along the specimen's axes or turned at random (uniformly over all rotations; in a
//      one-layer disc about z only, so that its x and y radii stay in the layer);
//   3. every particle still without a grain whose centre lies inside the ellipsoid joins it;
//   4. repeat until every particle is in a grain. The first grains are whole ellipsoids, the
//      later ones irregular: the earlier grains took part of their space.
// BondGrains then gives each bond its properties: a bond inside a grain gets each of the four
// its grain's mean times a factor uniform on [1 - spread, 1 + spread] (the thesis' +-10 %); a
// bond between two grains is cement (4.9): the grains are neighbours because the pair is within
// the interlocking range. The grains take turns in a random order, and each cements its
// neighbours that have not had their turn: the cement between G_i and G_j carries G_i's mean
// strengths times the cement factor C_f (sigma_c^ij = C_f sigma_c^i, tau_c^ij = C_f tau_c^i,
// no spread) and G_i's mean stiffnesses, G_i being the one of the two whose turn came first.
//
// Every draw comes from its own named stream of the scene's seed (core/rng.hpp): a grain's
// properties and shape depend only on the seed and its index.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "dem/bond/bond.hpp"
#include "dem/particles.hpp"
#include "dem/vec3.hpp"

namespace rocklab::dem {

// The Weibull law (4.7) of one micro-parameter: scale eta0 and shape (heterogeneity index) m;
// m = 1e6 is practically constant (a draw leaves eta0 by more than 1e-5 with probability 4.5e-5).
struct WeibullLaw {
  double scale = 0.0;  // eta0
  double shape = 1e6;  // m
  double Sample(core::Rng& rng) const { return rng.Weibull(scale, shape); }
  // F(eta) = 1 - exp(-(eta / eta0)^m).
  double Cdf(double eta) const;
  // eta0 Gamma(1 + 1/m).
  double Mean() const;
};

struct GrainLaws {
  WeibullLaw normal_stiffness, shear_stiffness, tensile_strength, shear_strength;
};

struct GrainSettings {
  Vec3 r_min, r_max;  // m, per axis of the grain (before any turn)
  bool random_orientation = false;
  bool one_layer = false;      // the packing is one layer in z: turns about z only
  double spread = 0.1;         // a grain bond's properties within +-spread of the grain's mean
  double cement_factor = 0.5;  // C_f
};

struct Grain {
  std::uint32_t parent = 0;
  Vec3 centre;  // m, the parent's centre
  Vec3 radii;   // m, the ellipsoid's radii along its axes (4.8)
  std::array<Vec3, 3> axes{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};  // unit, in the specimen
  BondProperties mean;  // the grain's mean bond properties (4.7); radius_multiplier unused
  std::uint32_t particles = 0;
  std::uint32_t turn = 0;  // its place in the cementing order

  // Whether x lies inside the ellipsoid.
  bool Contains(const Vec3& x) const;
};

struct GrainMap {
  std::vector<Grain> grains;
  std::size_t grain_bonds = 0, cement_bonds = 0;
};

// Partitions the particles into grains, setting p.grain; `rng` is the scene's root generator.
GrainMap DrawGrains(Particles& p, const GrainSettings& settings, const GrainLaws& laws,
                    const core::Rng& rng);

// Gives every bond between grain particles its properties (the bond radius stays as made).
void BondGrains(GrainMap& map, const Particles& p, std::vector<Bond>& bonds,
                const GrainSettings& settings, const core::Rng& rng);

// A grain's shape as its particles give it: the spread (standard deviation) of their centres
// along the specimen's x, y and z, and along its principal axes (largest first; a one-layer
// packing: in the x-y plane, the third 0). aspect = principal[0] / principal[1], for grains of
// at least kShapeParticles particles (else 0): 1 for a round grain, R_a / R_b for a whole
// ellipsoid of radii R_a >= R_b.
struct GrainShape {
  Vec3 centroid;   // m
  Vec3 spread;     // m, along x, y, z
  Vec3 principal;  // m
  double aspect = 0;
};
inline constexpr std::uint32_t kShapeParticles = 5;

std::vector<GrainShape> MeasureGrains(const GrainMap& map, const Particles& p, bool one_layer);

// The particles on grain boundaries: those a cement bond holds. With `cemented_side`, only the
// bond's particle in the grain that was cemented (the later turn): one line of particles along
// each boundary, as the thesis draws them.
std::vector<std::uint8_t> BoundaryParticles(const GrainMap& map, const Particles& p,
                                            const std::vector<Bond>& bonds,
                                            bool cemented_side = false);

}  // namespace rocklab::dem
