// A bond law: what binds a pair of spheres into rock. The engine (dem/engine.hpp) holds one law
// for all its bonds, picked by name from the registry (dem/bond/registry.cpp, `[bond] model`),
// and calls it once per step and thread with a range of blocks of kLanes bonds, so the choice is
// made outside the laws' own SIMD loops. A law keeps its per-pair state as it likes; what every
// law hands the engine is the same layout, the BondView: the pairs (i < j, in pair order), a
// state byte per bond and this step's load and moments in blocks of kLanes. The engine sums
// those onto the particles, reports the breaks, books the energies and finds the time step
// with the law's stiffnesses.
//
// Adding a law: its files in dem/bond/, a class deriving from BondLaw, one line in the registry
// and its tests (tests/dem/).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dem/bond/bond.hpp"
#include "dem/contact.hpp"
#include "dem/particles.hpp"
#include "dem/simd.hpp"

namespace rocklab::dem {

// A bond's state byte: the BreakMode of its break for good in the low bits, then flags.
struct BondState {
  enum : std::uint8_t { kModeBits = 3, kTouching = 4, kReported = 8, kPad = 16 };
};

// The components of a bond's output: its load on j (3), its moment on j (3) and on i (3). The
// moment on i is the law's, -G - a_i n x L with G the couple and a_i the arm from i to the bond
// centre, so that the engine's sum reads it instead of the pair's positions.
inline constexpr std::size_t kOutParts = 9, kOutRecord = 8;
// How they lie, for `padded` bonds: bond k's record of kOutRecord floats at kOutRecord k holds
// the y and z of its moment on i, its load on j and its moment on j; the x of its moment on i is
// at kOutRecord padded + k. A particle's sum reads what one end of a bond gives it with one load
// of the record (as i its first five floats, as j its last six). c as in BondView::Out.
[[gnu::always_inline]] inline std::size_t OutIndex(std::size_t k, std::size_t c,
                                                   std::size_t padded) {
  constexpr std::size_t kSlot[kOutParts] = {2, 3, 4, 5, 6, 7, 0, 0, 1};
  return c == 6 ? kOutRecord * padded + k : kOutRecord * k + kSlot[c];
}

// What every law shows the engine: its pairs, their states and this step's loads. The arrays
// are padded to whole blocks of kLanes (padding: broken, reported and marked kPad).
struct BondView {
  const std::uint32_t* i = nullptr;
  const std::uint32_t* j = nullptr;
  const std::uint8_t* state = nullptr;
  // This step's load on j, its moment on j and its moment on i (kOutParts floats a bond, laid
  // out as OutIndex says).
  const float* out = nullptr;
  std::size_t count = 0, padded = 0;

  // Where component c of bond k's output is: 0-2 its load on j, 3-5 its moment on j, 6-8 on i.
  std::size_t Out(std::size_t k, std::size_t c) const { return OutIndex(k, c, padded); }
  Vec3 Load(std::size_t k) const { return {out[Out(k, 0)], out[Out(k, 1)], out[Out(k, 2)]}; }
  BreakMode Mode(std::size_t k) const {
    return static_cast<BreakMode>(state[k] & BondState::kModeBits);
  }
  bool Touching(std::size_t k) const { return (state[k] & BondState::kTouching) != 0; }
  bool Reported(std::size_t k) const { return (state[k] & BondState::kReported) != 0; }
};

// One step's input to a law: the particles' arrays, the contact law of the pairs' surfaces (a
// law that goes on as a contact after breaking uses it) and the step.
struct BondStep {
  const Vec3* x = nullptr;
  const Vec3* v = nullptr;
  const Vec3* w = nullptr;
  const double* radius = nullptr;
  std::size_t particles = 0;  // the arrays' length
  ContactProperties contact;
  bool contacts = true;  // false: the bonded pairs' surfaces do not touch (bonds only)
  double dt = 0.0;
};

// What a law's bonds held, dissipated and lost in a step (J), and how many broke for good.
struct BondWork {
  double strain = 0;    // the bonded pairs' contact strain energy (stored)
  double friction = 0;  // slip (dissipated)
  double damping = 0;   // dashpots (dissipated)
  double broken = 0;    // strain energy lost with the breaks of this step
  std::size_t broke = 0;
};

// A break for good as the engine reports it: the stress that broke the bond (Pa) and the
// strain energy it held then that the law did not book itself (J).
struct BrokenBond {
  double stress = 0;
  double energy = 0;
};

// A bond's springs: along its normal and across it (N/m), in bending and in twist (N m/rad).
struct BondSprings {
  double normal = 0, shear = 0, bending = 0, twisting = 0;
};

class BondLaw {
 public:
  virtual ~BondLaw() = default;
  virtual std::string_view name() const = 0;
  virtual BondView view() const = 0;
  // Advances the bonds of blocks [first, last) of kLanes by one step and stores their loads; a
  // bond that breaks for good gets its BreakMode in its state (unreported until Retire).
  virtual void Advance(const BondStep& step, std::size_t first, std::size_t last,
                       BondWork& work) = 0;
  // Bond k as a record (force and couple: what it carries now on j).
  virtual BondRecord Get(std::size_t k) const = 0;
  // Bond k just broke for good, n its pair's unit normal: its report.
  virtual BrokenBond Break(std::size_t k, const Vec3& n) const = 0;
  // Marks bond k's break reported (and forgets what a broken bond no longer carries).
  virtual void Retire(std::size_t k) = 0;
  // Strain energy held by the bonds at positions x, J.
  virtual double Energy(const Vec3* x) const = 0;
  // Bond k's springs as the time step sees them: zero once it no longer acts.
  virtual BondSprings Springs(std::size_t k) const = 0;
  // The stiffest spring of any bond, N/m (the round-off floor of the energy check).
  virtual double Stiffest() const = 0;
  virtual std::size_t MemoryBytes() const = 0;
};

// The flat joint's own keys (dem/bond/flat_joint.hpp), carried for whichever scene picks it.
struct FlatJointSettings {
  int radial_elements = 1;   // N_r: rings of the joint's disc
  int angular_elements = 4;  // N_alpha: sectors of each ring
  double friction_angle =
      0.0;  // rad, phi_b: a bonded element's shear strength c + sigma tan(phi_b)
  double residual_friction = 0.5;  // mu: an unbonded element's friction coefficient
  double slit_fraction =
      0.0;  // share of the bonded pairs installed as slits (unbonded faces that meet)
  std::uint64_t seed = 1;  // which elements are slits
};

// The choice of law and its settings.
struct BondLawChoice {
  std::string model = "parallel";
  FlatJointSettings flat_joint;
};

// The bonds between particles p under the chosen law (the law takes the list, and may release
// it before it allocates its own state).
using BondLawMaker = std::unique_ptr<BondLaw> (*)(std::vector<Bond>&& bonds, const Particles& p,
                                                  const BondLawChoice& choice);
struct BondLawEntry {
  std::string_view name;
  std::string_view summary;
  BondLawMaker make;
};
std::span<const BondLawEntry> BondLaws();
// The law of that name; an unknown name is an InputError naming `bond.model` and the laws there
// are.
std::unique_ptr<BondLaw> MakeBondLaw(std::vector<Bond> bonds, const Particles& p,
                                     const BondLawChoice& choice);

}  // namespace rocklab::dem
