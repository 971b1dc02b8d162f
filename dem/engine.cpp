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

PairKinematics Kinematics(const Particles& p, std::uint32_t i, std::uint32_t j) {
  return {p.position[i],
          p.position[j],
          p.velocity[i],
          p.velocity[j],
          p.angular_velocity[i],
          p.angular_velocity[j],
          p.radius[i],
          p.radius[j],
          std::sqrt(p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]))};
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

// The load and moment a contact puts on particle `end` refers to (j when its low bit is set):
// the force L on j (-L on i) acts at the middle of the overlap on the line of centres.
inline void AddContactLoad(const Particles& p, std::uint32_t i, std::uint32_t j, bool on_j,
                           const Vec3& load, Vec3& force, Vec3& moment) {
  const Vec3 d = p.position[j] - p.position[i];
  const double dist = Norm(d);
  const Vec3 n = (1.0 / dist) * d;
  const double ai = 0.5 * (dist + p.radius[i] - p.radius[j]);
  const Vec3 t = Cross(n, load);
  if (on_j) {
    force += load;
    moment -= (dist - ai) * t;
  } else {
    force -= load;
    moment -= ai * t;
  }
}

// -alpha |f| sign(v), the local damping force of one component (none where v = 0).
double Damping(double alpha, double f, double v) {
  return -alpha * std::abs(f) * ((v > 0 ? 1.0 : 0.0) - (v < 0 ? 1.0 : 0.0));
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
  std::vector<std::uint32_t> fill(bond_j_start_.begin(), bond_j_start_.end() - 1);
  for (std::size_t b = 0; b < nb; ++b)
    bond_ends_[fill[bonds_.j[b]]++] = static_cast<std::uint32_t>(b);
  // The arrays were grown by appends: give back their slack.
  for (auto* v :
       {&p_.position, &p_.velocity, &p_.angular_velocity, &p_.force, &p_.moment, &p_.external})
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

double Engine::CriticalTimeStep() const {
  const std::size_t n = p_.size();
  std::vector<double> k_t(n, 0.0), k_r(n, 0.0);
  // Every bonded pair may also touch, and every candidate pair: their contact springs count,
  // and at least one per particle (a particle alone can still hit another).
  std::vector<int> pairs(n, 0);
  for (std::size_t k = 0; k < bonds_.count; ++k) {
    ++pairs[bonds_.i[k]];
    ++pairs[bonds_.j[k]];
  }
  law_->AddStiffness(p_.radius.data(), k_t, k_r);
  if (o_.contacts) {
    for (const Contact& c : contacts_) {
      ++pairs[c.i];
      ++pairs[c.j];
    }
  }
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t q = 0; q < n; ++q) {
    if (p_.flags[q] & kFixed) continue;
    const auto [kc, kcs] = WithContactLaw(contact_props_.model, [&]<class Law>(Law) {
      return Law::StepStiffness(contact_props_, p_.radius[q]);
    });
    const double contacts =
        (o_.contacts ? std::max(1, pairs[q]) : 0) + static_cast<double>(walls_.size());
    const double kt = k_t[q] + contacts * kc;
    const double kr = k_r[q] + contacts * kcs * p_.radius[q] * p_.radius[q];
    if (kt > 0) dt = std::min(dt, std::sqrt(p_.mass[q] / kt));
    if (kr > 0) dt = std::min(dt, std::sqrt(p_.inertia[q] / kr));
  }
  return dt;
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
  if (!neighbours_.Stale(p_)) return;
  neighbours_.Build(p_);
  // The candidates that no bond joins (a bonded pair's contact is its bond's), keeping the
  // history of those that stay candidates (all three lists sorted by pair).
  std::vector<Contact> next;
  next.reserve(neighbours_.pairs().size());
  std::size_t old = 0, bond = 0;
  for (const auto& [i, j] : neighbours_.pairs()) {
    const std::pair key{i, j};
    while (bond < bonds_.count && std::pair{bonds_.i[bond], bonds_.j[bond]} < key) ++bond;
    if (bond < bonds_.count && bonds_.i[bond] == i && bonds_.j[bond] == j) continue;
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
  next.shrink_to_fit();
  contacts_ = std::move(next);
  neighbours_.ReleasePairs();
  Incidence(p_.size(), contacts_, contact_start_, contact_ends_);
}

void Engine::Step() {
  const double dt = dt_;
  if (!std::isfinite(dt)) {
    throw core::InputError(
        core::Error{core::Location{{}, 0, 0, "scene"},
                    "nothing in the scene limits the time step (no bond, contact or wall)",
                    "particles that interact, or a time step set explicitly"});
  }
  RefreshContacts();
  const std::size_t blocks = bonds_.padded / kLanes;
  const auto nb = static_cast<std::ptrdiff_t>(bonds_.count);
  const auto nc = static_cast<std::ptrdiff_t>(contacts_.size());
  const auto np = static_cast<std::ptrdiff_t>(p_.size());
  double strain = 0, friction = 0, damping = 0;
  BondWork bond_work;
  const BondStep bond_step{p_.position.data(),
                           p_.velocity.data(),
                           p_.angular_velocity.data(),
                           p_.radius.data(),
                           contact_props_,
                           o_.contacts,
                           dt};
  const bool use_contacts = o_.contacts;
  // Threads only where there is work for them (a fork costs microseconds).
  const bool parallel = nb + nc + np > kParallelWork;
#pragma omp parallel if (parallel)
  {
    // Each pair advances its own record: the bonds in one call of their law per thread (its
    // share of the blocks, as a static schedule gives them)...
    const auto threads = static_cast<std::size_t>(omp_get_num_threads()),
               me = static_cast<std::size_t>(omp_get_thread_num());
    BondWork mine;
    law_->Advance(bond_step, blocks * me / threads, blocks * (me + 1) / threads, mine);
#pragma omp critical(rocklab_dem_bond_work)
    {
      bond_work.strain += mine.strain;
      bond_work.friction += mine.friction;
      bond_work.damping += mine.damping;
      bond_work.broken += mine.broken;
      bond_work.broke += mine.broke;
    }
    WithContactLaw(contact_props_.model, [&]<class Law>(Law) {
#pragma omp for schedule(static) reduction(+ : strain, friction, damping)
      for (std::ptrdiff_t q = 0; q < nc; ++q) {
        Contact& c = contacts_[static_cast<std::size_t>(q)];
        PairWork work;
        UpdateContact<Law>(c, Kinematics(p_, c.i, c.j), contact_props_, dt, work);
        strain += work.strain;
        friction += work.friction;
        damping += work.damping;
      }
    });
    // ... then each particle sums its pairs' loads in pair order.
#pragma omp for schedule(static)
    for (std::ptrdiff_t q = 0; q < np; ++q) {
      const auto k = static_cast<std::size_t>(q);
      Vec3 f = p_.external[k], m;
      // As i: the load L on j is -L on k, and the moment G on j is -G - (x_j - x_k) x L on k.
      for (std::uint32_t b = bond_first_[k]; b < bond_first_[k + 1]; ++b) {
        const Vec3 load = bonds_.Load(b);
        f -= load;
        m -= bonds_.Moment(b) + Cross(p_.position[bonds_.j[b]] - p_.position[k], load);
      }
      for (std::uint32_t e = bond_j_start_[k]; e < bond_j_start_[k + 1]; ++e) {
        f += bonds_.Load(bond_ends_[e]);
        m += bonds_.Moment(bond_ends_[e]);
      }
      if (use_contacts) {
        for (std::uint32_t e = contact_start_[k]; e < contact_start_[k + 1]; ++e) {
          const Contact& c = contacts_[contact_ends_[e] >> 1];
          if (c.touching) AddContactLoad(p_, c.i, c.j, contact_ends_[e] & 1, c.load, f, m);
        }
      }
      p_.force[k] = f;
      p_.moment[k] = m;
    }
  }
  // Breaks of this step, in bond order.
  energy_.broken += bond_work.broken;
  for (std::size_t q = 0, broke = bond_work.broke; broke > 0 && q < bonds_.count; ++q) {
    if (bonds_.Mode(q) == BreakMode::kNone || bonds_.Reported(q)) continue;
    --broke;
    const std::uint32_t i = bonds_.i[q], j = bonds_.j[q];
    const Vec3 d = p_.position[j] - p_.position[i];
    const Vec3 n = (1.0 / Norm(d)) * d;
    const BrokenBond report = law_->Break(q, n);
    BreakEvent e;
    e.time = time_;
    e.mode = bonds_.Mode(q);
    e.position = 0.5 * (p_.position[i] + p_.position[j]);
    e.normal = n;
    e.stress = report.stress;
    e.particle_i = i;
    e.particle_j = j;
    e.grain_i = p_.grain[i];
    e.grain_j = p_.grain[j];
    energy_.broken += report.energy;
    breaks_.push_back(e);
    law_->Retire(q);
  }
  const double contact_energy = strain + bond_work.strain;
  // The walls, one after the other (a particle may touch two): each adds its loads after the
  // pairs', in wall order.
  WallSums wall_sums;
  if (!walls_.empty()) {
    bool stale = walls_stale_ || wall_search_at_.size() != p_.size();
    const double limit = 0.0625 * neighbours_.skin() * neighbours_.skin();
    for (std::size_t k = 0; !stale && k < p_.size(); ++k) {
      const Vec3 d = p_.position[k] - wall_search_at_[k];
      stale = Dot(d, d) > limit;
    }
    if (stale) wall_search_at_ = p_.position;
    for (WallState& ws : walls_) {
      const Vec3 moved = ws.wall.point - ws.searched_at;
      RefreshWall(ws, stale || Dot(moved, moved) > limit);
      WithContactLaw(contact_props_.model,
                     [&]<class Law>(Law) { WallContacts<Law>(ws, dt, wall_sums); });
    }
    walls_stale_ = false;
  }
  double kinetic = 0, damp_work = 0, boundary = 0;
  std::ptrdiff_t bad = -1;
  const double alpha = o_.local_damping;
  // One particle: leapfrog with local damping, booking its energies.
  const auto one = [&](std::size_t k, double& ke, double& dw, double& bw, std::ptrdiff_t& worst) {
    const Vec3 f = p_.force[k], m = p_.moment[k];
    Vec3& v = p_.velocity[k];
    Vec3& w = p_.angular_velocity[k];
    if (p_.flags[k] & kFixed) {
      // A prescribed particle: what the assembly pushes on it, it pushes back, doing work.
      bw -= (Dot(f - p_.external[k], v) + Dot(m, w)) * dt;
    } else {
      const Vec3 v0 = v, w0 = w;
      Vec3 fd, md;
      if (alpha > 0) {
        fd = {Damping(alpha, f.x, v.x), Damping(alpha, f.y, v.y), Damping(alpha, f.z, v.z)};
        md = {Damping(alpha, m.x, w.x), Damping(alpha, m.y, w.y), Damping(alpha, m.z, w.z)};
      }
      v += (dt / p_.mass[k]) * (f + fd);
      w += (dt / p_.inertia[k]) * (m + md);
      const Vec3 vm = 0.5 * (v0 + v), wm = 0.5 * (w0 + w);
      dw -= (Dot(fd, vm) + Dot(md, wm)) * dt;
      bw += Dot(p_.external[k], vm) * dt;
      ke += 0.5 * p_.mass[k] * Dot(vm, vm) + 0.5 * p_.inertia[k] * Dot(wm, wm);
      if (!std::isfinite(v.x + v.y + v.z + w.x + w.y + w.z))
        worst = std::max(worst, static_cast<std::ptrdiff_t>(k));
    }
    p_.position[k] += dt * v;
  };
  // kLanes free particles at once: their 3 kLanes components of each array are contiguous, so
  // the same updates run on three packs of lanes (each component as `one` computes it).
  const auto groups = static_cast<std::ptrdiff_t>(p_.size() / kLanes);
  double* const force = reinterpret_cast<double*>(p_.force.data());
  double* const moment = reinterpret_cast<double*>(p_.moment.data());
  double* const velocity = reinterpret_cast<double*>(p_.velocity.data());
  double* const spin = reinterpret_cast<double*>(p_.angular_velocity.data());
  double* const position = reinterpret_cast<double*>(p_.position.data());
  const double* const external = reinterpret_cast<const double*>(p_.external.data());
#pragma omp parallel for if (parallel) schedule(static) reduction(+ : kinetic, damp_work, boundary) reduction(max : bad)
  for (std::ptrdiff_t g = 0; g < groups; ++g) {
    const std::size_t k0 = static_cast<std::size_t>(g) * kLanes;
    bool fixed = false;
    for (std::size_t l = 0; l < kLanes; ++l) fixed |= (p_.flags[k0 + l] & kFixed) != 0;
    if (fixed) {
      for (std::size_t l = 0; l < kLanes; ++l) one(k0 + l, kinetic, damp_work, boundary, bad);
      continue;
    }
    alignas(64) double mass[kLanes], inertia[kLanes], rate_v[kLanes], rate_w[kLanes];
    const Lanes mv(&p_.mass[k0], stdx::element_aligned), iv(&p_.inertia[k0], stdx::element_aligned);
    mv.copy_to(mass, stdx::vector_aligned);
    iv.copy_to(inertia, stdx::vector_aligned);
    (dt / mv).copy_to(rate_v, stdx::vector_aligned);
    (dt / iv).copy_to(rate_w, stdx::vector_aligned);
    Lanes ke = 0, dw = 0, bw = 0;
    LaneMask finite(true);
    const auto chunk = [&]<std::size_t C>(std::integral_constant<std::size_t, C>) {
      const std::size_t at = 3 * k0 + C * kLanes;
      // The particle of lane l of this chunk: (C kLanes + l) / 3.
      const auto per = [](const double* a) {
        return Lanes([a](auto l) { return a[(C * kLanes + l) / 3]; });
      };
      const Lanes f(force + at, stdx::element_aligned), m(moment + at, stdx::element_aligned);
      const Lanes v(velocity + at, stdx::element_aligned), w(spin + at, stdx::element_aligned);
      Lanes fd = 0, md = 0;
      if (alpha > 0) {
        const auto sign = [](const Lanes& x) {
          return Select(x > 0, Lanes(1), Lanes(0)) - Select(x < 0, Lanes(1), Lanes(0));
        };
        fd = -alpha * Abs(f) * sign(v);
        md = -alpha * Abs(m) * sign(w);
      }
      const Lanes vn = v + per(rate_v) * (f + fd), wn = w + per(rate_w) * (m + md);
      const Lanes vm = 0.5 * (v + vn), wm = 0.5 * (w + wn);
      dw -= (fd * vm + md * wm) * dt;
      bw += Lanes(external + at, stdx::element_aligned) * vm * dt;
      ke += 0.5 * per(mass) * (vm * vm) + 0.5 * per(inertia) * (wm * wm);
      finite = finite && stdx::isfinite(vn) && stdx::isfinite(wn);
      vn.copy_to(velocity + at, stdx::element_aligned);
      wn.copy_to(spin + at, stdx::element_aligned);
      (Lanes(position + at, stdx::element_aligned) + dt * vn)
          .copy_to(position + at, stdx::element_aligned);
    };
    chunk(std::integral_constant<std::size_t, 0>{});
    chunk(std::integral_constant<std::size_t, 1>{});
    chunk(std::integral_constant<std::size_t, 2>{});
    kinetic += Sum(ke);
    damp_work += Sum(dw);
    boundary += Sum(bw);
    if (!stdx::all_of(finite)) {
      for (std::size_t l = 0; l < kLanes; ++l) {
        const Vec3 &v = p_.velocity[k0 + l], &w = p_.angular_velocity[k0 + l];
        if (!std::isfinite(v.x + v.y + v.z + w.x + w.y + w.z))
          bad = std::max(bad, static_cast<std::ptrdiff_t>(k0 + l));
      }
    }
  }
  for (std::size_t k = static_cast<std::size_t>(groups) * kLanes; k < p_.size(); ++k)
    one(k, kinetic, damp_work, boundary, bad);
  if (bad >= 0) {
    throw core::NumericalError(
        fmt::format("DEM state not finite at step {} (t = {:.6g} s): particle {} at ({:.4g}, "
                    "{:.4g}, {:.4g}) m; the time step "
                    "{:.4g} s against the critical {:.4g} s, or a stiffness or load out of range",
                    steps_, time_, bad, p_.position[static_cast<std::size_t>(bad)].x,
                    p_.position[static_cast<std::size_t>(bad)].y,
                    p_.position[static_cast<std::size_t>(bad)].z, dt_, CriticalTimeStep()),
        core::NumericalContext{static_cast<std::int64_t>(steps_), time_,
                               static_cast<std::int64_t>(bad), "particle"});
  }
  for (WallState& ws : walls_) ws.wall.point += dt * ws.wall.velocity;
  energy_.kinetic = kinetic;
  energy_.contact = contact_energy + wall_sums.energy;
  energy_.friction += wall_sums.friction;
  energy_.damping += wall_sums.damping;
  energy_.boundary += wall_sums.work;
  energy_.friction += friction + bond_work.friction;
  energy_.damping += damping + bond_work.damping + damp_work;
  energy_.boundary += boundary;
  // Energy growth: more stored than was there and was put in (checked every kEnergyEvery steps,
  // when the bonds' strain energy is summed).
  time_ += dt;
  ++steps_;
  if (o_.check_energy && (steps_ % kEnergyEvery == 0 || steps_ < kEnergyEvery)) CheckEnergy();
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

namespace {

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
         bytes(p_.moment) + bytes(p_.external) + bytes(p_.radius) + bytes(p_.mass) +
         bytes(p_.inertia) + bytes(p_.grain) + bytes(p_.flags) + law_->MemoryBytes() +
         bytes(contacts_) + bytes(bond_first_) + bytes(bond_j_start_) + bytes(bond_ends_) +
         bytes(contact_start_) + bytes(contact_ends_) + neighbours_.MemoryBytes();
}

}  // namespace rocklab::dem
