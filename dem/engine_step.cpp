// Engine::Step: the pairs' loads (bonds, then candidate contacts, then each particle's sum), the
// breaks of the step, the walls, and the leapfrog integration with its energy books.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "dem/engine.hpp"

namespace rocklab::dem {

namespace {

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

// Particle k's load (f) and moment (m) from its bonds, in pair order: as i, the load L on j is
// -L on k, with the law's moment on i; then as j. One load of a bond's record (OutIndex) gives
// what it puts on that end; each component is summed in the same order as one by one.
struct BondEnds {
  const float* out;
  const float* moment_i_x;  // the x of each bond's moment on i (the one outside its record)
  const std::uint32_t* ends;

  void Sum(std::uint32_t first, std::uint32_t last, std::uint32_t end_first, std::uint32_t end_last,
           Vec3& f, Vec3& m) const {
#if defined(__AVX512F__)
    // The lanes as the record's floats. As i: (m.y, m.z, f) in lanes 0-4, each record's added
    // with +1 (its moment on i) and -1 (its load; exact, so one rounding as a subtraction's).
    const __m512d as_i = _mm512_setr_pd(1, 1, -1, -1, -1, 0, 0, 0);
    __m512d sum = _mm512_setzero_pd();
    double mx = 0;
    for (std::uint32_t b = first; b < last; ++b) {
      sum = _mm512_fmadd_pd(as_i, _mm512_cvtps_pd(_mm256_loadu_ps(out + kOutRecord * b)), sum);
      mx += moment_i_x[b];
    }
    // As j: (f, m) in lanes 2-7, where a record has its load and moment on j.
    sum = _mm512_permutexvar_pd(_mm512_setr_epi64(0, 1, 2, 3, 4, 5, 0, 1), sum);
    sum = _mm512_mask_broadcastsd_pd(sum, 0x20, _mm_set_sd(mx));
    for (std::uint32_t e = end_first; e < end_last; ++e)
      sum = _mm512_add_pd(sum, _mm512_cvtps_pd(_mm256_loadu_ps(out + kOutRecord * ends[e])));
    alignas(64) double lanes[8];
    _mm512_store_pd(lanes, sum);
    f = {lanes[2], lanes[3], lanes[4]};
    m = {lanes[5], lanes[6], lanes[7]};
#else
    f = m = Vec3{};
    for (std::uint32_t b = first; b < last; ++b) {
      const float* r = out + kOutRecord * b;
      f -= Vec3{r[2], r[3], r[4]};
      m += Vec3{moment_i_x[b], r[0], r[1]};
    }
    for (std::uint32_t e = end_first; e < end_last; ++e) {
      const float* r = out + kOutRecord * ends[e];
      f += Vec3{r[2], r[3], r[4]};
      m += Vec3{r[5], r[6], r[7]};
    }
#endif
  }
};

// -alpha |f| sign(v), the local damping force of one component (none where v = 0).
double Damping(double alpha, double f, double v) {
  return -alpha * std::abs(f) * ((v > 0 ? 1.0 : 0.0) - (v < 0 ? 1.0 : 0.0));
}

// The largest Moved2 of the kLanes particles from k0 (positions `x`, snapshot `at`). With
// AVX-512: their 24 coordinates and snapshot floats by three loads each, the differences split
// into x, y and z lanes by two permutes a component, each square summed as Moved2's Dot
// (fma(z, z, fma(x, x, y y))), so the maximum is the one particle by particle gives.
double GroupMoved2(const Vec3* x, const Vec3T<float>* at, std::size_t k0) {
#if defined(__AVX512F__)
  const double* a = &x[k0].x;
  const float* b = &at[k0].x;
  __m512d d[3];
  for (int r = 0; r < 3; ++r)
    d[r] = _mm512_sub_pd(_mm512_loadu_pd(a + 8 * r),
                         _mm512_maskz_cvtps_pd(0xFF, _mm256_loadu_ps(b + 8 * r)));
  // Component c of particle p is coordinate 3 p + c: particles 0-4 (and 5's x) lie in d[0] and
  // d[1], the rest in d[2] (lanes c - 1, c + 2, c + 5; 5's x in d[1]).
  const auto split = [&d](int c) {
    const __m512i low = _mm512_setr_epi64(c, c + 3, c + 6, c + 9, c + 12, 15, 0, 0);
    const int five = c == 0 ? 5 : 8 + c - 1;
    const __m512i high = _mm512_setr_epi64(0, 1, 2, 3, 4, five, 8 + c + 2, 8 + c + 5);
    return _mm512_permutex2var_pd(_mm512_permutex2var_pd(d[0], low, d[1]), high, d[2]);
  };
  const __m512d dx = split(0), dy = split(1), dz = split(2);
  const __m512d m2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy)));
  // The maximum of the lanes (by the maskz forms: GCC 12's plain ones read an undefined
  // register it then reports, PR 105593).
  const __m256d half = _mm256_max_pd(_mm512_maskz_extractf64x4_pd(0xF, m2, 0),
                                     _mm512_maskz_extractf64x4_pd(0xF, m2, 1));
  const __m128d q = _mm_max_pd(_mm256_castpd256_pd128(half), _mm256_extractf128_pd(half, 1));
  return _mm_cvtsd_f64(_mm_max_sd(q, _mm_unpackhi_pd(q, q)));
#else
  double most = 0;
  for (std::size_t k = k0; k < k0 + kLanes; ++k) most = std::max(most, Moved2(x[k], at[k]));
  return most;
#endif
}

void Add(BondWork& to, const BondWork& from) {
  to.strain += from.strain;
  to.friction += from.friction;
  to.damping += from.damping;
  to.broken += from.broken;
  to.broke += from.broke;
}

}  // namespace

void Engine::Step() {
  const double dt = dt_;
  if (!std::isfinite(dt)) {
    throw core::InputError(
        core::Error{core::Location{{}, 0, 0, "scene"},
                    "nothing in the scene limits the time step (no bond, contact or wall)",
                    "particles that interact, or a time step set explicitly"});
  }
  RefreshContacts();
  // Threads only where there is work for them (a fork costs microseconds).
  const bool parallel =
      static_cast<std::ptrdiff_t>(bonds_.count + contacts_.size() + p_.size()) > kParallelWork;
  const StepWork pairs = PairLoads(parallel);
  energy_.broken += pairs.bonds.broken;
  ReportBreaks(pairs.bonds.broke);
  const WallSums walls = WallLoads();
  const Motion motion = Integrate(parallel);
  for (WallState& ws : walls_) ws.wall.point += dt * ws.wall.velocity;
  energy_.kinetic = motion.kinetic;
  energy_.contact = pairs.contacts.strain + pairs.bonds.strain + walls.energy;
  energy_.friction += walls.friction;
  energy_.damping += walls.damping;
  energy_.boundary += walls.work;
  energy_.friction += pairs.contacts.friction + pairs.bonds.friction;
  energy_.damping += pairs.contacts.damping + pairs.bonds.damping + motion.damping;
  energy_.boundary += motion.boundary;
  // Energy growth: more stored than was there and was put in (checked every kEnergyEvery steps,
  // when the bonds' strain energy is summed).
  time_ += dt;
  ++steps_;
  if (o_.check_energy && (steps_ % kEnergyEvery == 0 || steps_ < kEnergyEvery)) CheckEnergy();
}

Engine::StepWork Engine::PairLoads(bool parallel) {
  StepWork sum;
  const BondStep bond_step{p_.position.data(),
                           p_.velocity.data(),
                           p_.angular_velocity.data(),
                           p_.radius.data(),
                           p_.size(),
                           contact_props_,
                           o_.contacts,
                           dt_};
#pragma omp parallel if (parallel)
  {
    // Each pair advances its own record: the candidate contacts first (their loop ends on a
    // barrier, after which every contact's load is there), then the bonds and the particles' sums.
    BondWork contacts;
    WithContactLaw(contact_props_.model, [&]<class Law>(Law) { AdvanceContacts<Law>(contacts); });
#pragma omp critical(rocklab_dem_pair_work)
    Add(sum.contacts, contacts);
    BondsAndSums(bond_step, omp_get_thread_num(), omp_get_num_threads());
  }
  for (const BondWork& work : chunk_work_) Add(sum.bonds, work);
  return sum;
}

// Inside the parallel region: this thread's share of the candidate contacts (a static schedule).
template <class Law>
void Engine::AdvanceContacts(BondWork& mine) {
  const auto nc = static_cast<std::ptrdiff_t>(contacts_.size());
#pragma omp for schedule(static)
  for (std::ptrdiff_t q = 0; q < nc; ++q) {
    Contact& c = contacts_[static_cast<std::size_t>(q)];
    PairWork work;
    UpdateContact<Law>(c, Kinematics(p_, c.i, c.j), contact_props_, dt_, work);
    mine.strain += work.strain;
    mine.friction += work.friction;
    mine.damping += work.damping;
  }
}

// Inside the parallel region, thread t of `threads`: an even share of the bonds, chunk by chunk,
// and the sums of the particles whose bonds end there (each particle's force and moment from its
// pairs, in pair order), each summed once its bonds are done, while their outputs are still in
// cache. A particle that has a bond in an earlier thread's share waits for the barrier.
void Engine::BondsAndSums(const BondStep& step, int t, int threads) {
  const std::size_t blocks = bonds_.padded / kLanes, chunks = chunk_work_.size(), np = p_.size();
  const auto ut = static_cast<std::size_t>(t), nt = static_cast<std::size_t>(threads);
  const std::size_t c0 = chunks * ut / nt, c1 = chunks * (ut + 1) / nt;
  const auto bond_at = [this](std::size_t c) {
    return std::min(bonds_.count, c * kChunkBlocks * kLanes);
  };
  const std::size_t b0 = bond_at(c0);
  // The particles whose bonds as i end in the share, [k0, k1) (bond_first_ rises with k).
  const auto owned_from = [this](std::size_t bond) {
    return static_cast<std::size_t>(
        std::upper_bound(bond_first_.begin() + 1, bond_first_.end(), bond) -
        (bond_first_.begin() + 1));
  };
  const std::size_t k0 = ut == 0 ? 0 : owned_from(b0);
  const std::size_t k1 = ut + 1 == nt ? np : owned_from(bond_at(c1));
  const auto before_share = [this, b0](std::size_t k) { return first_bond_[k] < b0; };
  const BondEnds ends{bonds_.out, bonds_.out + kOutRecord * bonds_.padded, bond_ends_.data()};
  const auto sum = [&](std::size_t k) {
    Vec3 f, m;
    ends.Sum(bond_first_[k], bond_first_[k + 1], bond_j_start_[k], bond_j_start_[k + 1], f, m);
    if (o_.contacts) {
      for (std::uint32_t e = contact_start_[k]; e < contact_start_[k + 1]; ++e) {
        const Contact& c = contacts_[contact_ends_[e] >> 1];
        if (c.touching) AddContactLoad(p_, c.i, c.j, contact_ends_[e] & 1, c.load, f, m);
      }
    }
    p_.force[k] = f;
    p_.moment[k] = m;
  };
  std::size_t next = k0;
  for (std::size_t c = c0; c < c1; ++c) {
    BondWork& work = chunk_work_[c];
    work = {};
    law_->Advance(step, c * kChunkBlocks, std::min(blocks, (c + 1) * kChunkBlocks), work);
    for (const std::size_t done = bond_at(c + 1); next < k1 && bond_first_[next + 1] <= done;
         ++next)
      if (!before_share(next)) sum(next);
  }
  for (; next < k1; ++next)
    if (!before_share(next)) sum(next);
#pragma omp barrier
  for (std::size_t k = b0 > 0 ? k0 : k1; k < k1; ++k)  // none waits where no share is earlier
    if (before_share(k)) sum(k);
}

// The breaks of this step, in bond order, each reported once.
void Engine::ReportBreaks(std::size_t broke) {
  for (std::size_t q = 0; broke > 0 && q < bonds_.count; ++q) {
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
}

// One particle: leapfrog with local damping, booking its energies.
[[gnu::always_inline]] inline void Engine::IntegrateOne(std::size_t k, double& ke, double& dw,
                                                        double& bw, std::ptrdiff_t& worst) {
  const double dt = dt_, alpha = o_.local_damping;
  const Vec3 f = p_.force[k], m = p_.moment[k];
  Vec3& v = p_.velocity[k];
  Vec3& w = p_.angular_velocity[k];
  if (p_.flags[k] & kFixed) {
    // A prescribed particle: what the assembly pushes on it, it pushes back, doing work.
    bw -= (Dot(f, v) + Dot(m, w)) * dt;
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
    ke += 0.5 * p_.mass[k] * Dot(vm, vm) + 0.5 * p_.inertia[k] * Dot(wm, wm);
    if (!std::isfinite(v.x + v.y + v.z + w.x + w.y + w.z))
      worst = std::max(worst, static_cast<std::ptrdiff_t>(k));
  }
  p_.position[k] += dt * v;
}

// kLanes free particles from k0 at once: their 3 kLanes components of each array are contiguous,
// so the same updates run on three packs of lanes (each component as IntegrateOne computes it).
[[gnu::always_inline]] inline void Engine::IntegrateGroup(std::size_t k0, double& kinetic,
                                                          double& damp_work, std::ptrdiff_t& bad) {
  const double dt = dt_, alpha = o_.local_damping;
  double* const force = reinterpret_cast<double*>(p_.force.data());
  double* const moment = reinterpret_cast<double*>(p_.moment.data());
  double* const velocity = reinterpret_cast<double*>(p_.velocity.data());
  double* const spin = reinterpret_cast<double*>(p_.angular_velocity.data());
  double* const position = reinterpret_cast<double*>(p_.position.data());
  alignas(64) double mass[kLanes], inertia[kLanes], rate_v[kLanes], rate_w[kLanes];
  const Lanes mv(&p_.mass[k0], stdx::element_aligned), iv(&p_.inertia[k0], stdx::element_aligned);
  mv.copy_to(mass, stdx::vector_aligned);
  iv.copy_to(inertia, stdx::vector_aligned);
  (dt / mv).copy_to(rate_v, stdx::vector_aligned);
  (dt / iv).copy_to(rate_w, stdx::vector_aligned);
  Lanes ke = 0, dw = 0;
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
  if (stdx::all_of(finite)) return;
  for (std::size_t l = 0; l < kLanes; ++l) {
    const Vec3 &v = p_.velocity[k0 + l], &w = p_.angular_velocity[k0 + l];
    if (!std::isfinite(v.x + v.y + v.z + w.x + w.y + w.z))
      bad = std::max(bad, static_cast<std::ptrdiff_t>(k0 + l));
  }
}

// Every particle moved one step; the kinetic energy at mid-step, the damping's work and the
// fixed particles' work.
// The pass also finds how far the particles have moved since the neighbour list was built and
// since the walls' search, so that the next step's staleness tests need no scan of their own.
Engine::Motion Engine::Integrate(bool parallel) {
  double kinetic = 0, damp_work = 0, boundary = 0, moved = 0, wall_moved = 0;
  std::ptrdiff_t bad = -1;
  const std::size_t n = p_.size();
  const Vec3T<float>* const built =
      neighbours_.built_at().size() == n ? neighbours_.built_at().data() : nullptr;
  const Vec3T<float>* const searched =
      wall_search_at_.size() == n ? wall_search_at_.data() : nullptr;
  // The maxima by reference: inside the loop they are the threads' own copies of the reduction.
  const auto track = [this, built, searched](std::size_t k0, std::size_t count, double& most,
                                             double& wall_most) {
    for (std::size_t k = k0; k < k0 + count; ++k) {
      if (built) most = std::max(most, Moved2(p_.position[k], built[k]));
      if (searched) wall_most = std::max(wall_most, Moved2(p_.position[k], searched[k]));
    }
  };
  const auto groups = static_cast<std::ptrdiff_t>(n / kLanes);
#pragma omp parallel for if (parallel) schedule(static) reduction(+ : kinetic, damp_work, boundary) reduction(max : bad, moved, wall_moved)
  for (std::ptrdiff_t g = 0; g < groups; ++g) {
    const std::size_t k0 = static_cast<std::size_t>(g) * kLanes;
    bool fixed = false;
    for (std::size_t l = 0; l < kLanes; ++l) fixed |= (p_.flags[k0 + l] & kFixed) != 0;
    if (fixed) {
      for (std::size_t l = 0; l < kLanes; ++l)
        IntegrateOne(k0 + l, kinetic, damp_work, boundary, bad);
    } else {
      IntegrateGroup(k0, kinetic, damp_work, bad);
    }
    if (built) moved = std::max(moved, GroupMoved2(p_.position.data(), built, k0));
    if (searched) wall_moved = std::max(wall_moved, GroupMoved2(p_.position.data(), searched, k0));
  }
  const std::size_t tail = static_cast<std::size_t>(groups) * kLanes;
  for (std::size_t k = tail; k < n; ++k) IntegrateOne(k, kinetic, damp_work, boundary, bad);
  track(tail, n - tail, moved, wall_moved);
  if (bad >= 0) ThrowNotFinite(static_cast<std::size_t>(bad));
  moved2_ = moved;
  wall_moved2_ = wall_moved;
  return Motion{kinetic, damp_work, boundary};
}

void Engine::ThrowNotFinite(std::size_t particle) const {
  const Vec3& x = p_.position[particle];
  throw core::NumericalError(
      fmt::format("DEM state not finite at step {} (t = {:.6g} s): particle {} at ({:.4g}, "
                  "{:.4g}, {:.4g}) m; the time step "
                  "{:.4g} s against the critical {:.4g} s, or a stiffness or load out of range",
                  steps_, time_, particle, x.x, x.y, x.z, dt_, CriticalTimeStep()),
      core::NumericalContext{static_cast<std::int64_t>(steps_), time_,
                             static_cast<std::int64_t>(particle), "particle"});
}

}  // namespace rocklab::dem
