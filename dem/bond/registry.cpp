// The bond laws a scene may name in `[bond] model`: one line a law.
#include <fmt/format.h>

#include <array>

#include "core/error.hpp"
#include "dem/bond/flat_joint.hpp"
#include "dem/bond/law.hpp"
#include "dem/bond/parallel_bond.hpp"

namespace rocklab::dem {

namespace {

std::unique_ptr<BondLaw> MakeParallel(std::vector<Bond>&& bonds, const Particles& p,
                                      const BondLawChoice&) {
  return std::make_unique<ParallelBondLaw>(std::move(bonds), p.mass);
}

std::unique_ptr<BondLaw> MakeFlatJoint(std::vector<Bond>&& bonds, const Particles& p,
                                       const BondLawChoice& choice) {
  return std::make_unique<FlatJointLaw>(bonds, p, choice.flat_joint);
}

constexpr std::array kLaws{
    BondLawEntry{"parallel",
                 "parallel bond (Potyondy and Cundall 2004): a cement cylinder, broken whole",
                 &MakeParallel},
    BondLawEntry{"flat_joint",
                 "flat joint (Potyondy 2012): a faceted interface broken element by element",
                 &MakeFlatJoint},
};

}  // namespace

std::span<const BondLawEntry> BondLaws() { return kLaws; }

std::unique_ptr<BondLaw> MakeBondLaw(std::vector<Bond> bonds, const Particles& p,
                                     const BondLawChoice& choice) {
  std::string names;
  for (const BondLawEntry& law : kLaws) {
    if (law.name == choice.model) return law.make(std::move(bonds), p, choice);
    names += fmt::format("{}{}", names.empty() ? "" : ", ", law.name);
  }
  throw core::InputError(
      core::Error{core::Location{{}, 0, 0, "bond.model"},
                  fmt::format("bond.model = \"{}\": no such bond law", choice.model),
                  fmt::format("one of: {}", names)});
}

}  // namespace rocklab::dem
