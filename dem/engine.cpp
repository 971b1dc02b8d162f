#include "dem/engine.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"

namespace rocklab::dem {

namespace {

double SmallestRadius(const Particles& p) {
  double r = std::numeric_limits<double>::infinity();
  for (const double x : p.radius) r = std::min(r, x);
  return r;
}

// For each particle, its pairs (index << 1 | 1 when it is the pair's j) in pair order: the
// order in which it sums their loads, the same on any number of threads.
template <class Pair>
void Incidence(std::size_t particles, const std::vector<Pair>& pairs,
               std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& ends) {
  start.assign(particles + 1, 0);
  for (const Pair& q : pairs) {
    ++start[q.i + 1];
    ++start[q.j + 1];
  }
  for (std::size_t k = 0; k < particles; ++k) start[k + 1] += start[k];
  ends.resize(2 * pairs.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t b = 0; b < pairs.size(); ++b) {
    ends[fill[pairs[b].i]++] = static_cast<std::uint32_t>(b << 1);
    ends[fill[pairs[b].j]++] = static_cast<std::uint32_t>(b << 1 | 1);
  }
}

// Bonds ordered by pair (i < j): the contact search skips them by one merge, the loop over them
// walks the particles in order, and each particle's bonds as i are one run.
std::vector<Bond> PairOrder(std::vector<Bond> bonds, std::size_t particles) {
  for (Bond& b : bonds) {
    ROCKLAB_CHECK(b.i < particles && b.j < particles && b.i != b.j,
                  "bond between unknown particles");
    if (b.i > b.j) std::swap(b.i, b.j);
  }
  std::stable_sort(bonds.begin(), bonds.end(), [](const Bond& a, const Bond& b) {
    return std::pair{a.i, a.j} < std::pair{b.i, b.j};
  });
  for (std::size_t b = 1; b < bonds.size(); ++b) {
    ROCKLAB_CHECK(bonds[b].i != bonds[b - 1].i || bonds[b].j != bonds[b - 1].j,
                  "two bonds between one pair");
  }
  return bonds;
}

// Where a sphere at x meets a wall: the unit normal from the wall into it, and the distance of
// its centre from the surface (negative through it). Beyond a curved wall's span the jaw goes on
// as a flat shoulder: the plane normal to `normal` through the arc's ends.
bool WallGeometry(const Wall& w, const Vec3& x, Vec3& n, double& depth) {
  if (w.radius <= 0) {
    n = w.normal;
    depth = Dot(x - w.point, w.normal);
    return true;
  }
  Vec3 d = x - (w.point + w.radius * w.normal);
  d -= Dot(d, w.axis) * w.axis;
  const double dist = Norm(d);
  if (!(dist > 0)) return false;
  n = (-1.0 / dist) * d;
  if (w.half_angle < 3.141592653589793 && Dot(n, w.normal) < std::cos(w.half_angle)) {
    n = w.normal;
    depth = Dot(x - w.point, w.normal) - w.radius * (1 - std::cos(w.half_angle));
    return true;
  }
  depth = w.radius - dist;
  return true;
}

}  // namespace

Engine::Engine(Particles particles, std::vector<Bond> bonds, const ContactProperties& contact,
               const EngineOptions& options)
    : p_(std::move(particles)),
      law_(MakeBondLaw(PairOrder(std::move(bonds), p_.size()), p_, options.bond_law)),
      bonds_(law_->view()),
      contact_props_(contact),
      o_(options),
      neighbours_(options.skin > 0 ? options.skin : 0.1 * SmallestRadius(p_)) {
  for (std::size_t k = 0; k < p_.size(); ++k) {
    if (!(p_.mass[k] > 0) || !(p_.radius[k] > 0)) {
      throw core::InputError(core::Error{
          core::Location{{}, 0, 0, "specimen"},
          fmt::format("particle {} has radius {} m and mass {} kg", k, p_.radius[k], p_.mass[k]),
          "positive radius and density"});
    }
  }
  ROCKLAB_CHECK(bonds_.padded % kLanes == 0, "the bond law's blocks are not the engine's");
  const std::size_t nb = bonds_.count;
  bond_first_.assign(p_.size() + 1, 0);
  bond_j_start_.assign(p_.size() + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    ++bond_first_[bonds_.i[b] + 1];
    ++bond_j_start_[bonds_.j[b] + 1];
  }
  for (std::size_t k = 0; k < p_.size(); ++k) {
    bond_first_[k + 1] += bond_first_[k];
    bond_j_start_[k + 1] += bond_j_start_[k];
  }
  bond_ends_.resize(nb);
  chunk_work_.resize((bonds_.padded / kLanes + kChunkBlocks - 1) / kChunkBlocks);
  std::vector<std::uint32_t> fill(bond_j_start_.begin(), bond_j_start_.end() - 1);
  for (std::size_t b = 0; b < nb; ++b)
    bond_ends_[fill[bonds_.j[b]]++] = static_cast<std::uint32_t>(b);
  // A particle's bonds as j come before its bonds as i (their i is lower), each run ascending.
  first_bond_.resize(p_.size());
  for (std::size_t k = 0; k < p_.size(); ++k) {
    first_bond_[k] = bond_j_start_[k] < bond_j_start_[k + 1] ? bond_ends_[bond_j_start_[k]]
                     : bond_first_[k] < bond_first_[k + 1]   ? bond_first_[k]
                                                             : static_cast<std::uint32_t>(nb);
  }
  // The arrays were grown by appends: give back their slack.
  for (auto* v : {&p_.position, &p_.velocity, &p_.angular_velocity, &p_.force, &p_.moment})
    v->shrink_to_fit();
  for (auto* v : {&p_.radius, &p_.mass, &p_.inertia}) v->shrink_to_fit();
  p_.grain.shrink_to_fit();
  p_.flags.shrink_to_fit();
  RefreshContacts();
  dt_ = o_.safety_factor * CriticalTimeStep();
  energy_.bond = BondEnergy();
  for (std::size_t k = 0; k < p_.size(); ++k) {
    energy_.kinetic += 0.5 * p_.mass[k] * Dot(p_.velocity[k], p_.velocity[k]) +
                       0.5 * p_.inertia[k] * Dot(p_.angular_velocity[k], p_.angular_velocity[k]);
  }
  // Particles that overlap at the start hold the contact springs' energy.
  const auto overlap_energy = [this](std::uint32_t i, std::uint32_t j) {
    const double ri = p_.radius[i], rj = p_.radius[j],
                 overlap = ri + rj - Norm(p_.position[j] - p_.position[i]);
    if (!(overlap > 0)) return 0.0;
    return WithContactLaw(contact_props_.model, [&]<class Law>(Law) {
      return Law::Response(overlap, ri * rj / (ri + rj), 1.0, contact_props_).energy;
    });
  };
  for (const Contact& c : contacts_) energy_.contact += overlap_energy(c.i, c.j);
  for (std::size_t b = 0; b < bonds_.count; ++b)
    energy_.contact += overlap_energy(bonds_.i[b], bonds_.j[b]);
  initial_ = energy_.kinetic + energy_.bond + energy_.contact;
  // What round-off alone can store: every pair's springs stretched by a few ulps of the
  // specimen's coordinates (at rest, the forces are nothing but that), so that a still assembly
  // does not read as a growing one.
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3& x : p_.position) {
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  const double stiffest =
      std::max({contact_props_.normal_stiffness, contact_props_.shear_stiffness, law_->Stiffest()});
  const double reach = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x),
                                 std::abs(hi.y), std::abs(hi.z)});
  const double ulps = p_.size() > 0 ? 16 * std::numeric_limits<double>::epsilon() * reach : 0.0;
  round_off_ =
      static_cast<double>(bonds_.count + contacts_.size() + p_.size()) * stiffest * ulps * ulps;
}

// Sphere q's block row: its bonds (each with the contact its pair can make), its candidate
// contacts and the walls, each in its direction.
SphereStiffness Engine::StiffnessOf(std::size_t q) const {
  SphereStiffness k;
  const Vec3 x = p_.position[q];
  const auto inertia = [this](std::size_t s) {
    return SphereInertia{p_.mass[s], p_.inertia[s], p_.radius[s]};
  };
  const SphereInertia self = inertia(q);
  const auto [kc, kcs] = WithContactLaw(contact_props_.model, [&]<class Law>(Law) {
    return Law::StepStiffness(contact_props_, self.arm);
  });
  const double cn = o_.contacts ? kc : 0.0, cs = o_.contacts ? kcs : 0.0;
  std::size_t pairs = 0;
  // A pair's contact point lies where the engine and the laws put it, mid-way through the gap or
  // overlap: a_q = (d + r_q - r_o) / 2 from q, d - a_q from its partner.
  const auto pair = [&](std::uint32_t other, BondSprings s) {
    const Vec3 d = p_.position[other] - x;
    const double dist = Norm(d);
    SphereInertia near = self, partner = inertia(other);
    near.arm = std::max(self.arm, 0.5 * (dist + self.arm - partner.arm));
    partner.arm = std::max(partner.arm, dist - near.arm);
    s.normal += cn;
    s.shear += cs;
    ++pairs;
    if (dist > 0) {
      k.AddPair((1.0 / dist) * d, near, &partner, s);
    } else {
      k.AddAnyDirection(near, &partner, s);
    }
  };
  for (std::uint32_t b = bond_first_[q]; b < bond_first_[q + 1]; ++b)
    pair(bonds_.j[b], law_->Springs(b));
  for (std::uint32_t e = bond_j_start_[q]; e < bond_j_start_[q + 1]; ++e)
    pair(bonds_.i[bond_ends_[e]], law_->Springs(bond_ends_[e]));
  const BondSprings contact{kc, kcs};
  if (o_.contacts) {
    for (std::uint32_t e = contact_start_[q]; e < contact_start_[q + 1]; ++e) {
      const Contact& c = contacts_[contact_ends_[e] >> 1];
      pair(c.i == q ? c.j : c.i, BondSprings{});
    }
    // A sphere alone can still hit another (one of its own size).
    if (pairs == 0) k.AddAnyDirection(self, &self, contact);
  }
  for (const WallState& ws : walls_) {
    Vec3 n;
    double depth = 0;
    if (WallGeometry(ws.wall, x, n, depth)) {
      k.AddPair(-1.0 * n, self, nullptr, contact);
    } else {
      k.AddAnyDirection(self, nullptr, contact);
    }
  }
  return k;
}

double Engine::CriticalTimeStep() const {
  const auto n = static_cast<std::ptrdiff_t>(p_.size());
  double rate2 = 0.0;
#pragma omp parallel for if (n > 4096) schedule(static) reduction(max : rate2)
  for (std::ptrdiff_t q = 0; q < n; ++q) {
    const auto k = static_cast<std::size_t>(q);
    if (p_.flags[k] & kFixed) continue;
    rate2 = std::max(rate2, StiffnessOf(k).LargestRate2(p_.mass[k], p_.inertia[k]));
  }
  return rate2 > 0 ? 2.0 / std::sqrt(rate2) : std::numeric_limits<double>::infinity();
}

void Engine::SetTimeStep(double dt) {
  const double critical = CriticalTimeStep();
  if (!(dt > 0) || dt > critical) {
    throw core::InputError(core::Error{
        core::Location{{}, 0, 0, "time"},
        fmt::format("time step {:.4g} s is not stable: the critical step of this assembly "
                    "is {:.4g} s (stiffest particle: sqrt(m / sum k))",
                    dt, critical),
        "a step of at most the critical one (time.safety_factor <= 1)"});
  }
  dt_ = dt;
  user_time_step_ = true;
}

void Engine::RefreshContacts() {
  if (!o_.contacts) return;
  if (!neighbours_.StaleAfter(p_.size(), moved2_)) return;
  // The candidates that no bond joins (a bonded pair's contact is its bond's: the list leaves
  // the bonds out), keeping the history of those that stay candidates (both sorted by pair).
  neighbours_.Build(p_, SortedPairs{bonds_.i, bonds_.j, bonds_.count});
  moved2_ = 0;
  std::vector<Contact> next;
  next.reserve(neighbours_.pairs().size());
  std::size_t old = 0;
  for (const auto& [i, j] : neighbours_.pairs()) {
    const std::pair key{i, j};
    while (old < contacts_.size() && std::pair{contacts_[old].i, contacts_[old].j} < key) ++old;
    if (old < contacts_.size() && contacts_[old].i == i && contacts_[old].j == j) {
      next.push_back(contacts_[old]);
    } else {
      Contact c;
      c.i = i;
      c.j = j;
      next.push_back(c);
    }
  }
  contacts_ = std::move(next);
  neighbours_.ReleasePairs();
  Incidence(p_.size(), contacts_, contact_start_, contact_ends_);
}

void Engine::CheckEnergy() {
  energy_.bond = BondEnergy();
  const double budget = initial_ + std::max(0.0, energy_.boundary);
  const double held = energy_.kinetic + energy_.bond + energy_.contact;
  if (held > 2.0 * budget + round_off_ && held > 1e-300) {
    throw core::NumericalError(
        fmt::format("DEM energy grows at step {} (t = {:.6g} s): {:.4g} J held against {:.4g} J "
                    "available; the time step {:.4g} s "
                    "(critical {:.4g} s) is not stable for this assembly",
                    steps_, time_, held, budget, dt_, CriticalTimeStep()),
        core::NumericalContext{static_cast<std::int64_t>(steps_), time_, {}, {}});
  }
}

double Engine::BondEnergy() const { return law_->Energy(p_.position.data()); }

const Energies& Engine::energies() {
  energy_.bond = BondEnergy();
  return energy_;
}

std::size_t Engine::AddWall(const Wall& wall) {
  WallState ws;
  ws.wall = wall;
  const double len = Norm(wall.normal), axis = Norm(wall.axis);
  ROCKLAB_CHECK(len > 0, "a wall needs a normal");
  ROCKLAB_CHECK(wall.radius >= 0 && (wall.radius == 0 || axis > 0),
                "a curved wall needs a radius and an axis");
  ws.wall.normal = (1.0 / len) * wall.normal;
  if (wall.radius > 0) ws.wall.axis = (1.0 / axis) * wall.axis;
  walls_.push_back(std::move(ws));
  walls_stale_ = true;
  if (!user_time_step_) dt_ = o_.safety_factor * CriticalTimeStep();
  return walls_.size() - 1;
}

void Engine::RadiiChanged() {
  neighbours_.Invalidate();
  walls_stale_ = true;
}

void Engine::RefreshWall(WallState& ws, bool search) {
  if (!search && !walls_stale_) return;
  ws.searched_at = ws.wall.point;
  std::vector<std::uint32_t> near;
  std::vector<Vec3> shear;
  const double skin = neighbours_.skin();
  std::size_t old = 0;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    Vec3 n;
    double depth = 0;
    WallGeometry(ws.wall, p_.position[k], n, depth);
    if (depth - p_.radius[k] >= skin) continue;
    while (old < ws.near.size() && ws.near[old] < k) ++old;
    near.push_back(static_cast<std::uint32_t>(k));
    shear.push_back(old < ws.near.size() && ws.near[old] == k ? ws.shear[old] : Vec3{});
  }
  ws.near = std::move(near);
  ws.shear = std::move(shear);
  ws.load.assign(ws.near.size(), Vec3{});
}

template <class Law>
void Engine::WallContacts(WallState& ws, double dt, WallSums& sums) {
  const Wall& w = ws.wall;
  const auto count = static_cast<std::ptrdiff_t>(ws.near.size());
  double energy = 0, friction = 0, damping = 0, work = 0;
#pragma omp parallel for if (count > 4096) schedule(static) reduction(+ : energy, friction, damping, work)
  for (std::ptrdiff_t c = 0; c < count; ++c) {
    const auto q = static_cast<std::size_t>(c);
    const std::uint32_t k = ws.near[q];
    const double r = p_.radius[k];
    Vec3 n;
    double depth = 0;
    const bool on = WallGeometry(w, p_.position[k], n, depth);
    const double overlap = r - depth;
    ws.load[q] = {};
    Vec3& fs = ws.shear[q];
    if (!on || overlap <= 0.0) {
      fs = {};
      continue;
    }
    const Vec3 arm = -(r - 0.5 * overlap) * n;  // particle centre to contact point
    const Vec3 vc =
        p_.velocity[k] + Cross(p_.angular_velocity[k], arm) - w.velocity;  // particle against wall
    const double vn = Dot(vc, n);
    const Vec3 vs = vc - vn * n;
    // The wall as a half-space of the particles' material: r* = r, m* = m.
    const NormalResponseT<double> law =
        Law::Response(overlap, r, std::sqrt(p_.mass[k]), contact_props_);
    const double cn = law.damped ? law.normal_damping : 0.0,
                 cs = law.damped ? law.shear_damping : 0.0;
    const double fn = std::max(0.0, law.force - cn * vn);
    fs -= Dot(fs, n) * n;
    fs -= (law.shear_stiffness * dt) * vs;
    const double limit = w.friction * fn, norm = Norm(fs);
    if (norm > limit) {
      friction += limit * (norm - limit) * law.shear_compliance;
      fs = norm > 0 ? (limit / norm) * fs : Vec3{};
    }
    const Vec3 force = fn * n + fs - cs * vs;
    damping += ((law.force - fn) * vn + cs * Dot(vs, vs)) * dt;
    energy += law.energy + 0.5 * Dot(fs, fs) * law.shear_compliance;
    work += Dot(force, w.velocity) * dt;
    ws.load[q] = force;
    p_.force[k] += force;
    p_.moment[k] += Cross(arm, force);
  }
  // The push on the wall, summed in particle order (the same on any thread count).
  double along = 0.0;
  for (const Vec3& f : ws.load) along += Dot(f, w.normal);
  ws.force = along;
  sums.energy += energy;
  sums.friction += friction;
  sums.damping += damping;
  sums.work += work;
}

// The walls, one after the other (a particle may touch two): each adds its loads after the
// pairs', in wall order.
Engine::WallSums Engine::WallLoads() {
  WallSums sums;
  if (walls_.empty()) return sums;
  // The particles' largest move since the search: Integrate's (wall_moved2_).
  // Each side, the spheres and the wall, may move a quarter of the skin.
  const double quarter = 0.25 * neighbours_.skin();
  const bool stale = walls_stale_ || wall_search_at_.size() != p_.size() ||
                     wall_search_at_.Beyond(wall_moved2_, quarter);
  if (stale) {
    wall_search_at_.Take(p_.position);
    wall_moved2_ = 0;
  }
  for (WallState& ws : walls_) {
    const Vec3 moved = ws.wall.point - ws.searched_at;
    RefreshWall(ws, stale || Dot(moved, moved) > quarter * quarter);
    WithContactLaw(contact_props_.model, [&]<class Law>(Law) { WallContacts<Law>(ws, dt_, sums); });
  }
  walls_stale_ = false;
  return sums;
}

std::size_t Engine::touching_pairs() const {
  const auto touching = [](const auto& v) {
    return static_cast<std::size_t>(
        std::count_if(v.begin(), v.end(), [](const auto& c) { return c.touching; }));
  };
  std::size_t bonded = 0;
  for (std::size_t b = 0; b < bonds_.count; ++b) bonded += bonds_.Touching(b) ? 1 : 0;
  return touching(contacts_) + bonded;
}

void Engine::Run(std::uint64_t steps) {
  for (std::uint64_t s = 0; s < steps; ++s) Step();
}

std::vector<std::array<double, 6>> Engine::StressVolumes() const {
  std::vector<std::array<double, 6>> sv(p_.size(), std::array<double, 6>{});
  // arm (x) force, symmetrised, added to particle k.
  const auto add = [&sv](std::size_t k, const Vec3& arm, const Vec3& f) {
    auto& s = sv[k];
    s[0] += arm.x * f.x;
    s[1] += arm.y * f.y;
    s[2] += arm.z * f.z;
    s[3] += 0.5 * (arm.x * f.y + arm.y * f.x);
    s[4] += 0.5 * (arm.y * f.z + arm.z * f.y);
    s[5] += 0.5 * (arm.z * f.x + arm.x * f.z);
  };
  // Every pair's force on j acts at the middle of its gap or overlap on the line of centres.
  const auto pair = [&](std::uint32_t i, std::uint32_t j, const Vec3& load) {
    const Vec3 d = p_.position[j] - p_.position[i];
    const double dist = Norm(d);
    const Vec3 n = (1.0 / dist) * d;
    const double ai = 0.5 * (dist + p_.radius[i] - p_.radius[j]);
    add(j, (ai - dist) * n, load);
    add(i, ai * n, -1.0 * load);
  };
  for (std::size_t b = 0; b < bonds_.count; ++b) pair(bonds_.i[b], bonds_.j[b], bonds_.Load(b));
  for (const Contact& c : contacts_) {
    if (c.touching) pair(c.i, c.j, c.load);
  }
  for (const WallState& ws : walls_) {
    for (std::size_t q = 0; q < ws.near.size(); ++q) {
      const std::uint32_t k = ws.near[q];
      Vec3 n;
      double depth = 0;
      if (Dot(ws.load[q], ws.load[q]) == 0 || !WallGeometry(ws.wall, p_.position[k], n, depth))
        continue;
      add(k, -(0.5 * (p_.radius[k] + depth)) * n, ws.load[q]);
    }
  }
  return sv;
}

std::size_t Engine::MemoryBytes() const {
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(p_.position) + bytes(p_.velocity) + bytes(p_.angular_velocity) + bytes(p_.force) +
         bytes(p_.moment) + bytes(p_.radius) + bytes(p_.mass) + bytes(p_.inertia) +
         bytes(p_.grain) + bytes(p_.flags) + law_->MemoryBytes() + bytes(contacts_) +
         bytes(bond_first_) + bytes(bond_j_start_) + bytes(bond_ends_) + bytes(first_bond_) +
         bytes(contact_start_) + bytes(contact_ends_) + neighbours_.MemoryBytes() +
         wall_search_at_.MemoryBytes();
}

}  // namespace rocklab::dem
