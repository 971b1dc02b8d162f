#include "shpb/reduce.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "shpb/dispersion.hpp"
#include "shpb/pochhammer_chree.hpp"
#include "shpb/pulse.hpp"
#include "shpb/reduce_detail.hpp"

namespace rocklab::shpb {

namespace {

using detail::CheckPolarityAndOrder;
using detail::ClipFinding;
using detail::Context;
using detail::DispersionPeakChange;
using detail::FindClippedGauges;
using detail::GaugeSpread;
using detail::LoadingBranch;
using detail::SpecimenHistories;
using detail::WaveEnergies;

constexpr std::size_t kMinBaseline = 16;

std::vector<double> Minus(const std::vector<double>& v, double level) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] - level;
  return out;
}

// Cosine ramps over the first `a` and last `b` samples, so a segment starts and ends at zero.
void Taper(std::vector<double>& s, std::size_t a, std::size_t b) {
  for (std::size_t k = 0; k < a && k < s.size(); ++k) {
    s[k] *=
        0.5 * (1.0 - std::cos(std::numbers::pi * static_cast<double>(k) / static_cast<double>(a)));
  }
  for (std::size_t k = 0; k < b && k < s.size(); ++k) {
    s[s.size() - 1 - k] *=
        0.5 * (1.0 - std::cos(std::numbers::pi * static_cast<double>(k) / static_cast<double>(b)));
  }
}

// The face wave from the gauge samples [start, start + length) of `channel`, with pads of up to
// `pad_before` and `pad_after` samples of context, moved by `distance` and re-sampled on a grid
// `grid_shift_samples` away.
std::vector<double> FaceWave(const std::vector<double>& channel, std::size_t start,
                             std::size_t length, std::size_t pad_before, std::size_t pad_after,
                             double distance, double grid_shift_samples, double dt,
                             const BarWave& bar, ModeShape shape = ModeShape::kNone) {
  pad_before = std::min(pad_before, start);
  pad_after = std::min(pad_after, channel.size() - (start + length));
  std::vector<double> segment(
      channel.begin() + static_cast<std::ptrdiff_t>(start - pad_before),
      channel.begin() + static_cast<std::ptrdiff_t>(start + length + pad_after));
  Taper(segment, pad_before, pad_after);
  const std::vector<double> moved =
      Propagate(segment, dt, distance, grid_shift_samples * dt, bar, shape);
  return {moved.begin() + static_cast<std::ptrdiff_t>(pad_before),
          moved.begin() + static_cast<std::ptrdiff_t>(pad_before + length)};
}

// A pulse shaper's tail: the incident pulse, detected to where it falls below the threshold,
// still runs when its reflection returns to the gauge (n_r samples after `begin`). When it is a
// tail by then (below half the pulse's peak over the last tenth before the return), the window
// ends at the return, and a note says how much of the pulse was left; else `end` stays and the
// overlap is refused by the caller.
std::size_t TailCut(const Context& c, const std::vector<double>& inc, std::size_t begin,
                    std::size_t end, std::size_t n_r, ReduceResult& r) {
  double peak = 0.0, late = 0.0;
  for (std::size_t i = begin; i < end; ++i) peak = std::max(peak, inc[i]);
  for (std::size_t i = begin + n_r - n_r / 10; i < begin + n_r; ++i)
    late = std::max(late, std::abs(inc[i]));
  if (!(late < 0.5 * peak)) return end;
  r.notes.push_back(
      fmt::format("the incident pulse's tail (up to {:.0f} % of its peak at t = {:.2f} us) runs on "
                  "past the return of "
                  "its reflection at {:.2f} us: the incident window ends there",
                  100 * late / peak, c.Us(begin + n_r - 1), c.Us(begin + n_r)));
  return begin + n_r;
}

// A pulse shaper's tail still on at the incident gauge when the reflection returns adds to the
// reflected pulse there. Its decay over the last tenth of the way before the return but the
// last quarter of it (where the reflection's foot may already show; all of it above 5 x noise
// and falling) is fitted by an exponential, A exp(-t / tau) in least squares on
// ln eps, and that continued under the reflected pulse is taken off a copy of the channel; empty
// when there is no such tail.
std::vector<double> WithoutIncidentTail(const Context& c, const std::vector<double>& inc,
                                        std::size_t begin, std::size_t r_start, double noise,
                                        ReduceResult& r) {
  const std::size_t m = std::max<std::size_t>(16, (r_start - begin) / 10);
  if (r_start < begin + 2 * m) return {};
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = r_start - m; i < r_start - m / 4; ++i) {
    if (!(inc[i] > 5.0 * noise)) return {};
    const double x = static_cast<double>(i) - static_cast<double>(r_start), y = std::log(inc[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const std::size_t fitted = m - m / 4;  // the samples of the fit
  const double n = static_cast<double>(fitted);
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);  // ln eps per sample
  if (!(slope < 0)) return {};
  const double level = std::exp((sy - slope * sx) / n);  // the tail's value at r_start
  std::vector<double> out = inc;
  for (std::size_t i = r_start; i < out.size(); ++i)
    out[i] -= level * std::exp(slope * static_cast<double>(i - r_start));
  r.notes.push_back(
      fmt::format("the incident pulse's tail ({:.3g} at t = {:.2f} us, decaying over {:.3g} us) "
                  "runs under the reflected pulse: "
                  "its exponential fit is taken off it",
                  level, c.Us(r_start), -1e6 * c.record.dt / slope));
  return out;
}

// The incident pulse's window [begin, end) (onset: its fractional onset sample) and the
// pre-trigger part [0, pre) whose baselines are taken off both channels.
struct Incident {
  std::size_t pre = 0, begin = 0, end = 0;
  double onset = 0.0;
  Baseline bi, bt;
  std::vector<double> inc, tr;  // the channels without their baselines
};

// Where the waves are: the travel times in whole samples (gauge to face n_i, the reflection's
// return n_r, incident to transmitted gauge n_t), the pulses' first samples and lengths, and
// the analysis window.
struct Placement {
  std::ptrdiff_t n_i = 0;
  std::size_t n_r = 0, n_t = 0;
  std::size_t length = 0, r_start = 0, t_start = 0, window = 0;
  std::optional<double> onset_r, onset_t;
};

// Samples of the rough baseline that finds the pulse (analysis.baseline_duration or a twentieth).
std::size_t BaselineCount(const Context& ctx) {
  const AnalysisOptions& analysis = ctx.config.analysis;
  const std::size_t n = ctx.record.size();
  if (!(analysis.baseline_duration > 0)) return std::max<std::size_t>(32, n / 20);
  const auto count = static_cast<std::size_t>(analysis.baseline_duration / ctx.record.dt);
  if (count < kMinBaseline || count >= n) {
    ctx.Bad(fmt::format("analysis.baseline_duration = {} s is {} samples",
                        analysis.baseline_duration, count),
            fmt::format("between {} samples and the record length", kMinBaseline),
            "analysis.baseline_duration");
  }
  return count;
}

// The pre-trigger part: a rough baseline from the record's start finds the pulse, whose foot
// then bounds the part used for the real one. Returns the pulse's first sample; sets `pre`.
std::size_t PreTrigger(const Context& ctx, const DetectOptions& detect, std::size_t& pre) {
  const std::size_t n = ctx.record.size();
  const std::size_t baseline_count = BaselineCount(ctx);
  const Baseline rough = MeasureBaseline(ctx.record.incident, baseline_count);
  CheckPolarityAndOrder(ctx, rough, baseline_count);
  std::string reason;
  const std::optional<Pulse> pulse =
      DetectPulse(Minus(ctx.record.incident, rough.level), 0, n, rough.noise, detect, reason);
  const auto& window = ctx.config.windows.incident;
  if (!pulse && !window) {
    ctx.Bad("no incident pulse found: " + reason,
            "a compressive incident pulse (check signals.compression_positive, the columns and the "
            "units)");
  }
  const std::size_t begin = window ? ctx.Index((*window)[0]) : pulse->begin;
  pre = ctx.config.analysis.baseline_duration > 0
            ? baseline_count
            : (begin > 8 ? begin - std::max<std::size_t>(4, begin / 50) : 0);
  if (pre < kMinBaseline) {
    ctx.Bad(
        fmt::format("the incident pulse starts at t = {:.2f} us, {} samples into the record",
                    ctx.Us(begin), begin),
        fmt::format("a pre-trigger part of at least {} samples for the baseline", kMinBaseline));
  }
  if (pre > begin) {
    ctx.Bad(fmt::format("analysis.baseline_duration reaches t = {:.2f} us, past the incident pulse "
                        "start at {:.2f} us",
                        ctx.Us(pre), ctx.Us(begin)),
            "a baseline that ends before the pulse", "analysis.baseline_duration");
  }
  return begin;
}

// The incident window of windows.incident, checked against the record.
void GivenIncidentWindow(const Context& ctx, Incident& in) {
  const std::array<double, 2>& w = *ctx.config.windows.incident;
  const std::size_t n = ctx.record.size();
  in.end = ctx.Index(w[1]);
  if (in.end <= in.begin + 8 || in.end > n) {
    ctx.Bad(fmt::format("windows.incident = [{}, {}] s", w[0], w[1]),
            fmt::format("a window of more than 8 samples inside the record [{:.6g}, {:.6g}] s",
                        ctx.record.Time(0), ctx.record.Time(n - 1)),
            "windows.incident");
  }
  in.onset = static_cast<double>(in.begin);
}

// The incident window detected on the baseline-free channel: from a little before the foot, so
// the window opens on a specimen at rest, to the pulse's end.
void DetectedIncidentWindow(const Context& ctx, const DetectOptions& detect, Incident& in) {
  const std::size_t n = ctx.record.size();
  std::string reason;
  const std::optional<Pulse> pulse = DetectPulse(in.inc, 0, n, in.bi.noise, detect, reason);
  if (!pulse) ctx.Bad("no incident pulse found: " + reason, "a compressive incident pulse");
  const std::size_t margin = std::max<std::size_t>(8, pulse->length() / 20);
  in.begin = pulse->begin > in.pre + margin ? pulse->begin - margin : in.pre;
  in.end = pulse->end;
  in.onset = pulse->onset;
  if (in.end >= n) {
    ctx.Bad(fmt::format("the incident pulse is cut by the record end: it starts at t = {:.2f} us "
                        "and is still on "
                        "at the last sample ({:.2f} us)",
                        ctx.Us(in.begin), ctx.Us(n - 1)),
            "a record that holds the whole incident pulse");
  }
}

Incident FindIncident(const Context& ctx, const DetectOptions& detect, ReduceResult& r) {
  Incident in;
  in.begin = PreTrigger(ctx, detect, in.pre);
  in.bi = MeasureBaseline(ctx.record.incident, in.pre);
  in.bt = MeasureBaseline(ctx.record.transmitted, in.pre);
  r.incident_noise = in.bi.noise;
  r.transmitted_noise = in.bt.noise;
  in.inc = Minus(ctx.record.incident, in.bi.level);
  in.tr = Minus(ctx.record.transmitted, in.bt.level);
  if (ctx.config.windows.incident) {
    GivenIncidentWindow(ctx, in);
  } else {
    DetectedIncidentWindow(ctx, detect, in);
  }
  return in;
}

// The reflected and transmitted pulses' starts by the chosen alignment: the bar geometry's travel
// times, or the pulses' onsets or feet matched to the incident's; windows.* override either.
void Align(const Context& ctx, const DetectOptions& detect, const Incident& in, Placement& p) {
  const AnalysisOptions& analysis = ctx.config.analysis;
  const std::size_t begin = in.begin, length = p.length;
  const auto search_from = [&](std::size_t s) { return s > length / 4 ? s - length / 4 : 0; };
  const auto shifted = [&](double at, double ref) {
    return static_cast<std::size_t>(std::llround(static_cast<double>(begin) + at - ref));
  };
  p.onset_r = DetectOnset(in.inc, std::max(search_from(p.r_start), in.end), p.r_start + length / 2,
                          in.bi.noise, detect);
  p.onset_t =
      DetectOnset(in.tr, search_from(p.t_start), p.t_start + length / 2, in.bt.noise, detect);
  if (analysis.alignment == Alignment::kOnset) {
    if (!p.onset_r || !p.onset_t) {
      ctx.Bad(
          "analysis.alignment = \"onset\" but the reflected or transmitted pulse has no clear "
          "onset",
          "alignment = \"geometry\", or pulses that rise clearly above the noise",
          "analysis.alignment");
    }
    p.r_start = shifted(*p.onset_r, in.onset);
    p.t_start = shifted(*p.onset_t, in.onset);
  }
  if (analysis.alignment == Alignment::kFoot) {
    const std::optional<double> foot_i = DetectFoot(in.inc, begin, in.end, in.bi.noise, detect);
    const std::optional<double> foot_r =
        DetectFoot(in.inc, std::max(search_from(p.r_start), in.end), p.r_start + length / 2,
                   in.bi.noise, detect);
    const std::optional<double> foot_t =
        DetectFoot(in.tr, search_from(p.t_start), p.t_start + length / 2, in.bt.noise, detect);
    if (!foot_i || !foot_r || !foot_t) {
      ctx.Bad("analysis.alignment = \"foot\" but a pulse has no clear foot",
              "alignment = \"geometry\", or pulses that rise clearly above the noise",
              "analysis.alignment");
    }
    p.r_start = shifted(*foot_r, *foot_i);
    p.t_start = shifted(*foot_t, *foot_i);
  }
  if (ctx.config.windows.reflected_start)
    p.r_start = ctx.Index(*ctx.config.windows.reflected_start);
  if (ctx.config.windows.transmitted_start)
    p.t_start = ctx.Index(*ctx.config.windows.transmitted_start);
}

// Travel times between gauges and faces, in whole samples; the incident window cut at the
// reflection's return when a shaper's tail runs on; the reflected and transmitted starts.
Placement PlaceWaves(const Context& ctx, const DetectOptions& detect, Incident& in,
                     ReduceResult& r) {
  const ShpbConfig& config = ctx.config;
  const double dt = ctx.record.dt;
  const double c0 = config.bars.Incident().WaveSpeed(), ct = config.bars.Transmitted().WaveSpeed();
  const double li = config.gauges.incident_distance, lt = config.gauges.transmitted_distance;
  Placement p;
  p.n_i = static_cast<std::ptrdiff_t>(std::llround(li / (c0 * dt)));
  p.n_r = static_cast<std::size_t>(std::llround(2.0 * li / (c0 * dt)));
  p.n_t = static_cast<std::size_t>(std::llround((li / c0 + lt / ct) / dt));
  if (!config.windows.incident && p.n_r < in.end - in.begin)
    in.end = TailCut(ctx, in.inc, in.begin, in.end, p.n_r, r);
  p.length = in.end - in.begin;
  r.incident_window = {ctx.record.Time(in.begin), ctx.record.Time(in.end),
                       ctx.record.TimeAt(in.onset)};
  if (p.n_r < p.length) {
    ctx.Bad(
        fmt::format("the reflected pulse returns to the incident gauge {:.1f} us after the "
                    "incident pulse starts, "
                    "before that {:.1f} us pulse has passed",
                    static_cast<double>(p.n_r) * dt * 1e6,
                    static_cast<double>(p.length) * dt * 1e6),
        fmt::format("gauges.incident_distance of at least c0 x pulse length / 2 = {:.3f} m (or a "
                    "shorter striker)",
                    0.5 * c0 * static_cast<double>(p.length) * dt),
        "gauges.incident_distance");
  }
  p.r_start = in.begin + p.n_r;
  p.t_start = in.begin + p.n_t;
  Align(ctx, detect, in, p);
  r.reflected_shift = (static_cast<double>(p.r_start) - static_cast<double>(in.begin + p.n_r)) * dt;
  r.transmitted_shift =
      (static_cast<double>(p.t_start) - static_cast<double>(in.begin + p.n_t)) * dt;
  return p;
}

// The analysis window: the incident pulse plus a fifth for the specimen's response to end (never
// past the reflection's return to the incident gauge, which would enter the incident's window),
// and the record must hold the later pulse's whole window.
void AnalysisWindow(const Context& ctx, Placement& p, ReduceResult& r) {
  const std::size_t n = ctx.record.size();
  p.window = std::min(p.length + p.length / 5, p.n_r);
  const std::size_t last = std::max(p.r_start, p.t_start);
  if (last + p.length > n) {
    const bool reflected = p.r_start >= p.t_start;
    ctx.Bad(fmt::format(
                "the {} pulse is cut by the record end: its window runs to t = {:.2f} us, the "
                "record to "
                "{:.2f} us",
                reflected ? "reflected" : "transmitted", ctx.Us(last + p.length), ctx.Us(n - 1)),
            "a record with more time after the trigger (or a shorter pulse)");
  }
  p.window = std::min(p.window, n - last);
  const auto onset_time = [&](const std::optional<double>& onset) {
    return onset ? std::optional<double>(ctx.record.TimeAt(*onset)) : std::nullopt;
  };
  r.reflected_window = {ctx.record.Time(p.r_start), ctx.record.Time(p.r_start + p.length),
                        onset_time(p.onset_r)};
  r.transmitted_window = {ctx.record.Time(p.t_start), ctx.record.Time(p.t_start + p.length),
                          onset_time(p.onset_t)};
}

// A transmitted pulse where the bar geometry puts it: its peak at least min_snr noise levels.
void CheckTransmitted(const Context& ctx, const DetectOptions& detect, const Incident& in,
                      const Placement& p) {
  double tr_peak = 0.0;
  for (std::size_t i = p.t_start; i < p.t_start + p.length; ++i)
    tr_peak = std::max(tr_peak, std::abs(in.tr[i]));
  if (tr_peak > detect.min_snr * in.bt.noise) return;
  ctx.Bad(fmt::format("no transmitted pulse between t = {:.2f} and {:.2f} us: its largest value "
                      "{:.3g} is {:.1f} "
                      "times the noise",
                      ctx.Us(p.t_start), ctx.Us(p.t_start + p.length), tr_peak,
                      in.bt.noise > 0 ? tr_peak / in.bt.noise : 0.0),
          "a transmitted pulse where the bar geometry puts it (check gauges.* and "
          "signals.transmitted_column)");
}

// The three gauge waves moved to the specimen's faces, each window with context around it: a
// quarter pulse, and on the side the waves are moved from, as far as dispersion spreads a pulse
// over its path (the slowest phase velocity's lag).
class FaceMover {
 public:
  FaceMover(const Context& ctx, const Incident& in, const Placement& p, ReduceResult& r)
      : ctx_(ctx), in_(in), p_(p), pad_(p.length / 4) {
    under_ = WithoutIncidentTail(ctx, in.inc, in.begin, p.r_start, in.bi.noise, r);
  }
  // The incident, reflected and transmitted face waves through bars `wi` and `wt`.
  std::array<std::vector<double>, 3> Move(const BarWave& wi, const BarWave& wt, ModeShape m) const {
    const double li = ctx_.config.gauges.incident_distance;
    const double lt = ctx_.config.gauges.transmitted_distance, dt = ctx_.record.dt;
    const std::size_t begin = in_.begin, window = p_.window;
    const std::size_t after_incident =
        p_.r_start > begin + window ? p_.r_start - (begin + window) : 0;
    const std::size_t before_reflected = p_.r_start > in_.end ? p_.r_start - in_.end : 0;
    const std::vector<double>& inc_r = under_.empty() ? in_.inc : under_;
    return {
        FaceWave(in_.inc, begin, window, Spread(li, wi), std::min(pad_, after_incident), li,
                 static_cast<double>(p_.n_i), dt, wi, m),
        FaceWave(inc_r, p_.r_start, window, std::min(pad_, before_reflected), Spread(li, wi), -li,
                 Grid(p_.n_r), dt, wi, m),
        FaceWave(in_.tr, p_.t_start, window, pad_, Spread(lt, wt), -lt, Grid(p_.n_t), dt, wt, m)};
  }

 private:
  std::size_t Spread(double z, const BarWave& bar) const {
    if (!bar.table) return pad_;
    const double lag = z / bar.c0 * (1.0 / bar.table->min() - 1.0);
    return std::max(
        pad_, std::min<std::size_t>(static_cast<std::size_t>(lag / ctx_.record.dt), 2 * p_.length));
  }
  // The face grid of a wave moved back from its gauge: the travel time's whole samples, so that
  // its window's first sample lands on the face window's first, wherever the alignment put it.
  double Grid(std::size_t travel) const {
    return static_cast<double>(p_.n_i - static_cast<std::ptrdiff_t>(travel));
  }

  const Context& ctx_;
  const Incident& in_;
  const Placement& p_;
  std::size_t pad_;
  std::vector<double> under_;  // the incident channel without a shaper's tail, or empty
};

// The gauge waves at the faces (with the dispersion corrections' effect on the peak), and the
// specimen's histories from them.
void FaceWavesAndHistories(const Context& ctx, const Incident& in, const Placement& p,
                           ReduceResult& r) {
  const AnalysisOptions& analysis = ctx.config.analysis;
  const BarOptions bar_i = ctx.config.bars.Incident(), bar_t = ctx.config.bars.Transmitted();
  std::shared_ptr<const PhaseVelocityTable> table_i, table_t;
  if (analysis.dispersion_correction) {
    table_i = PhaseVelocityTable::Shared(bar_i.poisson_ratio);
    table_t = PhaseVelocityTable::Shared(bar_t.poisson_ratio);
  }
  const BarWave wave_i{bar_i.WaveSpeed(), 0.5 * bar_i.diameter, table_i.get()};
  const BarWave wave_t{bar_t.WaveSpeed(), 0.5 * bar_t.diameter, table_t.get()};
  const FaceMover mover(ctx, in, p, r);
  const ModeShape shape = analysis.dispersion_correction && analysis.amplitude_correction
                              ? ModeShape::kGaugeToSection
                              : ModeShape::kNone;
  std::array<std::vector<double>, 3> waves = mover.Move(wave_i, wave_t, shape);
  r.incident = std::move(waves[0]);
  r.reflected = std::move(waves[1]);
  r.transmitted = std::move(waves[2]);
  const double dt = ctx.record.dt;
  SpecimenHistories(ctx.config, ctx.record.Time(in.begin) + static_cast<double>(p.n_i) * dt, dt, r);
  if (wave_i.table) {
    r.dispersion_peak_change =
        DispersionPeakChange(ctx.config,
                             mover.Move({wave_i.c0, wave_i.radius, nullptr},
                                        {wave_t.c0, wave_t.radius, nullptr}, ModeShape::kNone),
                             r.stress);
  }
}

// The peak: the top of a least-squares quartic through the samples around the largest one, so
// gauge noise neither lifts the peak nor moves its time as the bare maximum would; the strain and
// rate there; the strain-rate plateau before it and its equilibrium ratio. Returns the peak's
// fractional sample.
double PeakAndPlateau(const AnalysisOptions& analysis, double dt, ReduceResult& r) {
  const std::size_t window = r.stress.size();
  const auto [ip, half_width] = PeakWindow(r.stress);
  const PeakEstimate peak = RefinePeak(r.stress, ip, half_width);
  const auto at = [&](const std::vector<double>& v) {
    const auto j = std::min(static_cast<std::size_t>(peak.index), window - 2);
    const double f = peak.index - static_cast<double>(j);
    return (1.0 - f) * v[j] + f * v[j + 1];
  };
  r.peak_stress = peak.value;
  r.time_of_peak = r.time.front() + peak.index * dt;
  r.strain_at_peak = at(r.strain);
  r.strain_rate_at_peak = at(r.strain_rate);
  r.equilibrium_ratio_at_peak =
      r.back_force[ip] != 0.0 ? r.front_force[ip] / r.back_force[ip] : 0.0;
  const auto [best_a, best_b] = LongestPlateau(r.strain_rate, ip, analysis.plateau_fraction);
  if (best_b > best_a) {
    double sum = 0.0, lo = r.strain_rate[best_a], hi = lo, ratio_sum = 0.0;
    std::size_t ratio_count = 0;
    const double f2_max = *std::max_element(r.back_force.begin(), r.back_force.end());
    for (std::size_t j = best_a; j < best_b; ++j) {
      sum += r.strain_rate[j];
      lo = std::min(lo, r.strain_rate[j]);
      hi = std::max(hi, r.strain_rate[j]);
      if (r.back_force[j] > 0.05 * f2_max) {
        ratio_sum += r.front_force[j] / r.back_force[j];
        ++ratio_count;
      }
    }
    r.plateau = {sum / static_cast<double>(best_b - best_a), lo, hi, r.time[best_a],
                 r.time[best_b - 1]};
    r.equilibrium_ratio_plateau =
        ratio_count > 0 ? ratio_sum / static_cast<double>(ratio_count) : 0.0;
  } else {
    r.notes.push_back("the strain rate never rises above zero before the peak: no plateau");
  }
  LoadingBranch(analysis, ip, r);
  return peak.index;
}

// The crack-damage stress at crack.time (the specimen's clock), which must be in the window.
void CrackDamage(const Context& ctx, ReduceResult& r) {
  const double t = ctx.config.crack->time;
  if (t < r.time.front() || t > r.time.back()) {
    throw core::InputError(
        core::Error{core::Location{ctx.record.source, 0, 0, "crack.time"},
                    fmt::format("crack.time = {:.6g} s is outside the analysed window [{:.6g}, "
                                "{:.6g}] s (specimen clock)",
                                t, r.time.front(), r.time.back()),
                    "a crack time while the specimen is loaded"});
  }
  const double u = (t - r.time.front()) / ctx.record.dt;
  const auto j = std::min(static_cast<std::size_t>(u), r.time.size() - 2);
  const double f = u - static_cast<double>(j);
  r.crack_time = t;
  r.crack_damage_stress = (1.0 - f) * r.stress[j] + f * r.stress[j + 1];
  r.crack_damage_ratio = *r.crack_damage_stress / r.peak_stress;
}

// One pass of the reduction over the gauges the record averages; when some of them are clipped
// it stops there and returns them in `clipped`.
ReduceResult ReduceOnce(const ShpbConfig& config, const BarRecord& record,
                        std::vector<ClipFinding>& clipped) {
  const Context ctx{config, record};
  ReduceResult r;
  DetectOptions detect;
  detect.threshold_fraction = config.analysis.threshold_fraction;
  Incident in = FindIncident(ctx, detect, r);
  Placement p = PlaceWaves(ctx, detect, in, r);
  AnalysisWindow(ctx, p, r);
  CheckTransmitted(ctx, detect, in, p);
  clipped = FindClippedGauges(ctx, in.begin, in.end, p.r_start, p.t_start, p.length);
  if (!clipped.empty()) return r;
  GaugeSpread(ctx, BarSide::kIncident, in.pre, in.begin, in.end, r);
  GaugeSpread(ctx, BarSide::kTransmitted, in.pre, p.t_start, p.t_start + p.length, r);
  if (p.onset_t) {
    r.notes.push_back(
        fmt::format("transmitted pulse onset {:+.2f} us from its travel-time position",
                    (*p.onset_t - static_cast<double>(in.begin + p.n_t) -
                     (in.onset - static_cast<double>(in.begin))) *
                        record.dt * 1e6));
  }
  FaceWavesAndHistories(ctx, in, p, r);
  const double peak = PeakAndPlateau(config.analysis, record.dt, r);
  WaveEnergies(config, record.dt, peak, r);
  if (config.crack) CrackDamage(ctx, r);
  return r;
}

}  // namespace

ReduceResult Reduce(const ShpbConfig& config, const BarRecord& record) {
  std::optional<BarRecord> edited;  // the record with its clipped gauges left out
  std::vector<std::string> dropped;
  while (true) {
    std::vector<ClipFinding> clipped;
    ReduceResult r = ReduceOnce(config, edited ? *edited : record, clipped);
    if (clipped.empty()) {
      r.warnings.insert(r.warnings.begin(), dropped.begin(), dropped.end());
      return r;
    }
    if (!edited) edited = record;
    for (const ClipFinding& f : clipped) {
      GaugeSignal& g = edited->gauges[f.gauge];
      if (edited->Averaged(g.bar) < 2) {
        throw core::InputError(
            core::Error{core::Location{record.source, 0, 0, f.key}, f.what, f.expected});
      }
      g.dropped = f.what;
      dropped.push_back(fmt::format("{}: the gauge is left out of the {} bar's average ({} remain)",
                                    f.what, core::EnumToString(g.bar), edited->Averaged(g.bar)));
    }
    edited->Average();
  }
}

}  // namespace rocklab::shpb
