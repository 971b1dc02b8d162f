// The bonded-particle DEM engine: rigid spheres (4.1), (4.3) under a bond law of the registry
// (dem/bond/law.hpp: parallel bonds (4.4)-(4.6) or flat joints) and linear spring-dashpot contacts,
// local non-viscous damping, explicit central differences.
//
// Per step: every pair (bond, or candidate contact) advances its own record from its two
// particles' motion and stores its load and moment, each pair on any thread (the bond law is
// called once per thread with its share of the blocks of kLanes bonds); then every particle sums
// the loads of its pairs in a fixed order (pair order, as i and then as j), so a run gives the same
// result on any number of threads. A bonded pair's contact is computed with its bond, in the same
// pass. Then every free particle is integrated,
//   v(t + dt/2) = v(t - dt/2) + dt (F + F_damp) / m,  x(t + dt) = x(t) + dt v(t + dt/2),
// likewise the angular velocity with the moments, with the local damping of Cundall
// F_damp = -alpha |F| sign(v) per component. Fixed particles keep their prescribed velocity
// (platens). Energies are booked every step; a non-finite state or energy that grows beyond
// what the boundaries put in stops the run with the particle and the step named.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "dem/bond/law.hpp"
#include "dem/contact.hpp"
#include "dem/neighbours.hpp"
#include "dem/particles.hpp"
#include "dem/sphere_stiffness.hpp"

namespace rocklab::dem {

struct EngineOptions {
  double local_damping = 0.0;  // alpha
  double safety_factor = 0.8;  // of the critical time step
  double skin = 0.0;           // m, Verlet skin; 0: a tenth of the smallest radius
  bool contacts = true;        // false: bonds only (no contact search)
  // false: no energy-growth check (radius expansion puts in energy that no boundary books);
  // non-finite states are still caught.
  bool check_energy = true;
  BondLawChoice bond_law;  // the bonds' law and its settings
};

// A rigid platen: a plane, or a concave cylindrical surface (a curved jaw, or a container's
// mantle). Particles on its inner side touch it through the contact law (spring-dashpot,
// friction; `friction` may differ from the particles'). A curved wall of radius R has its axis
// through point + R normal along `axis`, and spans the angle half_angle either side of `point`
// (pi: the whole mantle); beyond its span a jaw goes on as a flat shoulder through the arc's
// ends, normal to `normal` (the jaw's body: nothing slips past its edges).
struct Wall {
  Vec3 point;     // m, a point of the surface (a curved wall's apex)
  Vec3 normal;    // unit, pointing into the specimen at `point`
  Vec3 velocity;  // m/s, prescribed
  double friction = 0.5;
  double radius = 0.0;                    // m, 0: a plane
  Vec3 axis{0, 0, 1};                     // a curved wall's axis
  double half_angle = 3.141592653589793;  // rad, a curved wall's half span
};

struct Energies {
  double kinetic = 0, bond = 0, contact = 0;  // J, stored now
  double friction = 0, damping = 0;           // J, dissipated so far
  double boundary = 0;                        // J, put in by the walls and fixed particles
  double broken = 0;                          // J, strain energy lost with broken bonds
  // Stored + dissipated - put in: constant in an exact integration (the balance).
  double Balance() const {
    return kinetic + bond + contact + friction + damping + broken - boundary;
  }
};

struct BreakEvent {
  double time = 0;  // s
  Vec3 position;    // m, bond centre
  Vec3 normal;
  BreakMode mode = BreakMode::kNone;
  double stress = 0;  // Pa, sigma_max (tension) or tau_max (shear) at the break
  std::uint32_t particle_i = 0, particle_j = 0;
  std::int32_t grain_i = -1, grain_j = -1;
};

class Engine {
 public:
  Engine(Particles particles, std::vector<Bond> bonds, const ContactProperties& contact,
         const EngineOptions& options);

  // The critical time step of central differences, 2 / w_max, with w_max^2 bounded above by
  // Gershgorin's theorem on the mass-scaled stiffness in 6 x 6 blocks (dem/sphere_stiffness.hpp):
  // each free particle's bonds, the contact springs of its bonded and candidate pairs (at least
  // one) and the walls, each in its direction.
  double CriticalTimeStep() const;
  double time_step() const { return dt_; }
  // Sets the step; a step that is not positive or above the critical one is an InputError
  // (key "time": the scene's safety factor or stiffnesses chose it).
  void SetTimeStep(double dt);
  void Step();
  void Run(std::uint64_t steps);

  // Adds a platen; returns its index. Walls move with their velocity every step.
  std::size_t AddWall(const Wall& wall);
  const Wall& wall(std::size_t w) const { return walls_[w].wall; }
  void SetWallVelocity(std::size_t w, const Vec3& v) { walls_[w].wall.velocity = v; }
  // The particles' push on the wall along its normal in the last step, N (compression positive).
  double WallForce(std::size_t w) const { return walls_[w].force; }
  // After the radii were changed from outside (packing by radius expansion): pairs and wall
  // contacts are searched again before the next step.
  void RadiiChanged();

  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  std::size_t bond_count() const { return bonds_.count; }
  // Bond k as a record (bonds in pair order, i < j).
  BondRecord bond(std::size_t k) const { return law_->Get(k); }
  BreakMode bond_mode(std::size_t k) const { return bonds_.Mode(k); }
  const BondLaw& bond_law() const { return *law_; }
  // The energy book at the present step (sums the bonds' strain energy).
  const Energies& energies();
  // Strain energy held by the intact bonds, J.
  double BondEnergy() const;
  const std::vector<BreakEvent>& breaks() const { return breaks_; }
  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  std::size_t candidate_pairs() const { return contacts_.size(); }
  // Pairs in contact (overlapping) at the last step.
  std::size_t touching_pairs() const;
  // Each particle's stress times its volume (Love-Weber), sigma V = sum over its bonds, contacts
  // and walls of (contact point - centre) (x) force on it, symmetrised; tension positive, Pa m^3,
  // as [xx, yy, zz, xy, yz, zx]. Divide by the volume a particle stands for.
  std::vector<std::array<double, 6>> StressVolumes() const;
  // Bytes held by the particle arrays, bonds, contacts and neighbour list.
  std::size_t MemoryBytes() const;

 private:
  void RefreshContacts();
  SphereStiffness StiffnessOf(std::size_t q) const;
  void CheckEnergy();
  struct WallState;
  struct WallSums {
    double energy = 0, friction = 0, damping = 0, work = 0;
  };
  void RefreshWall(WallState& ws, bool rebuilt);
  template <class Law>
  void WallContacts(WallState& ws, double dt, WallSums& sums);
  // One step's parts (dem/engine_step.cpp), in order.
  struct StepWork {
    BondWork bonds, contacts;  // the pairs' energies
  };
  struct Motion {
    double kinetic = 0, damping = 0, boundary = 0;  // J: at mid-step; the step's work
  };
  StepWork PairLoads(bool parallel);
  template <class Law>
  void AdvanceContacts(BondWork& mine);
  void BondsAndSums(const BondStep& step, int t, int threads);
  void ReportBreaks(std::size_t broke);
  WallSums WallLoads();
  Motion Integrate(bool parallel);
  void IntegrateOne(std::size_t k, double& ke, double& dw, double& bw, std::ptrdiff_t& worst);
  void IntegrateGroup(std::size_t k0, double& kinetic, double& damp_work, std::ptrdiff_t& bad);
  [[noreturn]] void ThrowNotFinite(std::size_t particle) const;
  static constexpr std::uint64_t kEnergyEvery = 64;  // steps between energy-growth checks
  // Pairs plus particles below which a step runs on one thread (a fork and its barriers cost
  // microseconds).
  static constexpr std::ptrdiff_t kParallelWork = 4096;
  // The bonds' blocks advance in chunks of this many, an even share of the chunks to each thread
  // (a static schedule: guided ones broke the threads' hold of their particles and took 30 % more
  // time); each chunk's energies are summed in chunk order, so that the sums do not depend on the
  // number of threads.
  static constexpr std::size_t kChunkBlocks = 64;

  Particles p_;
  std::unique_ptr<BondLaw> law_;
  BondView bonds_;  // the law's pairs, states and loads
  ContactProperties contact_props_;
  EngineOptions o_;
  NeighbourList neighbours_;
  std::vector<Contact> contacts_;
  // A wall's candidates: the particles whose surface is within the skin of it, searched again
  // once a particle or the wall has moved a quarter of the skin since the search.
  struct WallState {
    Wall wall;
    Vec3 searched_at;
    std::vector<std::uint32_t> near;  // particle indices, ascending
    std::vector<Vec3> shear;          // per candidate: shear spring force on it (history)
    std::vector<Vec3> load;           // per candidate: this step's force on the particle
    double force = 0.0;
  };
  std::vector<WallState> walls_;
  PositionSnapshot wall_search_at_;  // positions at the last wall search
  // The largest squared move of a particle since the neighbour list's build and since the wall
  // search, m^2 (found by Integrate).
  double moved2_ = 0.0, wall_moved2_ = 0.0;
  bool walls_stale_ = true;
  // Each particle's pairs. Bonds are in pair order, so particle k is the i of bonds
  // bond_first_[k] .. bond_first_[k + 1] and the j of bond_ends_[bond_j_start_[k] ..
  // bond_j_start_[k + 1]]; contacts: contact_start_[k] .. contact_start_[k + 1] in contact_ends_
  // (pair index << 1 | 1 for its j end).
  std::vector<std::uint32_t> bond_first_, bond_j_start_, bond_ends_, contact_start_, contact_ends_;
  // Each particle's first bond in pair order, as i or as j (the bond count where it has none).
  std::vector<std::uint32_t> first_bond_;
  std::vector<BondWork> chunk_work_;  // per chunk of kChunkBlocks bond blocks: this step's work
  double dt_ = 0.0;
  bool user_time_step_ = false;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  Energies energy_;
  double initial_ = 0.0;    // energy at the start
  double round_off_ = 0.0;  // J, energy the springs can hold from round-off alone
  std::vector<BreakEvent> breaks_;
};

}  // namespace rocklab::dem
