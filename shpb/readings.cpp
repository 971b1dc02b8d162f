// The readings of shpb::Reduce from the specimen histories: the peak and its window, the
// strain-rate plateau, the loading branch and the waves' energies.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "shpb/reduce_detail.hpp"

namespace rocklab::shpb {

std::pair<std::size_t, std::size_t> PeakWindow(std::span<const double> v) {
  // A running mean sees through the noise: its largest value centres the window, and where it
  // falls below 95 % of that value a low-order polynomial stops being a good model of the top.
  const std::size_t n = v.size();
  const std::size_t m = std::max<std::size_t>(1, n / 200);
  std::vector<double> mean(n);
  double sum = 0;
  std::size_t a = 0, b = 0;
  for (std::size_t j = 0; j < n; ++j) {
    while (b < std::min(n, j + m + 1)) sum += v[b++];
    while (a + m < j) sum -= v[a++];
    mean[j] = sum / static_cast<double>(b - a);
  }
  const auto centre =
      static_cast<std::size_t>(std::max_element(mean.begin(), mean.end()) - mean.begin());
  const double top = mean[centre];
  std::size_t left = 0;
  while (left < centre && mean[centre - left - 1] >= 0.95 * top) ++left;
  std::size_t right = 0;
  while (centre + right + 1 < n && mean[centre + right + 1] >= 0.95 * top) ++right;
  return {centre,
          std::clamp<std::size_t>(std::min(left, right), 3, std::max<std::size_t>(3, n / 10))};
}

PeakEstimate RefinePeak(std::span<const double> v, std::size_t ip, std::size_t half_width) {
  PeakEstimate raw{static_cast<double>(ip), v[ip]};
  if (ip < half_width || ip + half_width >= v.size() || half_width < 3) return raw;
  // Least-squares quartic in x = (j - ip) / half_width on [-1, 1] (normal equations, solved by
  // Gaussian elimination with partial pivoting): a quartic follows both sharp and flat tops.
  constexpr int kTerms = 5;
  double a[kTerms][kTerms + 1] = {};
  const auto h = static_cast<std::ptrdiff_t>(half_width);
  for (std::ptrdiff_t u = -h; u <= h; ++u) {
    const double x = static_cast<double>(u) / static_cast<double>(h);
    const double y = v[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(ip) + u)];
    double p[kTerms] = {1, x, x * x, x * x * x, x * x * x * x};
    for (int r = 0; r < kTerms; ++r) {
      for (int c = 0; c < kTerms; ++c) a[r][c] += p[r] * p[c];
      a[r][kTerms] += p[r] * y;
    }
  }
  for (int col = 0; col < kTerms; ++col) {
    int pivot = col;
    for (int r = col + 1; r < kTerms; ++r) {
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    }
    std::swap(a[col], a[pivot]);
    for (int r = 0; r < kTerms; ++r) {
      if (r == col) continue;
      const double f = a[r][col] / a[col][col];
      for (int c = col; c <= kTerms; ++c) a[r][c] -= f * a[col][c];
    }
  }
  double coef[kTerms];
  for (int r = 0; r < kTerms; ++r) coef[r] = a[r][kTerms] / a[r][r];
  const auto poly = [&](double x) {
    return coef[0] + x * (coef[1] + x * (coef[2] + x * (coef[3] + x * coef[4])));
  };
  // The polynomial's largest value on [-1, 1], on a fine grid refined by golden-section search.
  double best_x = 0.0;
  double best = poly(0.0);
  for (int k = -200; k <= 200; ++k) {
    const double x = k / 200.0;
    if (poly(x) > best) {
      best = poly(x);
      best_x = x;
    }
  }
  double lo = std::max(-1.0, best_x - 0.01), hi = std::min(1.0, best_x + 0.01);
  for (int it = 0; it < 40; ++it) {
    const double m1 = hi - 0.618 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
    if (poly(m1) < poly(m2)) {
      lo = m1;
    } else {
      hi = m2;
    }
  }
  best_x = 0.5 * (lo + hi);
  if (std::abs(best_x) > 0.95) return raw;  // the top is not inside the fitted range
  return {static_cast<double>(ip) + best_x * static_cast<double>(h), poly(best_x)};
}

std::pair<std::size_t, std::size_t> LongestPlateau(std::span<const double> rate, std::size_t last,
                                                   double fraction) {
  // Two-pointer sweep with monotone deques of the running maximum and minimum.
  std::size_t best_a = 0, best_b = 0;
  std::deque<std::size_t> hi, lo;
  std::size_t a = 0;
  last = std::min(last, rate.size() - 1);
  for (std::size_t b = 0; b <= last; ++b) {
    if (!(rate[b] > 0)) {
      hi.clear();
      lo.clear();
      a = b + 1;
      continue;
    }
    while (!hi.empty() && rate[hi.back()] <= rate[b]) hi.pop_back();
    while (!lo.empty() && rate[lo.back()] >= rate[b]) lo.pop_back();
    hi.push_back(b);
    lo.push_back(b);
    while (rate[lo.front()] < fraction * rate[hi.front()]) {
      ++a;
      if (hi.front() < a) hi.pop_front();
      if (lo.front() < a) lo.pop_front();
    }
    if (b + 1 - a > best_b - best_a) {
      best_a = a;
      best_b = b + 1;
    }
  }
  return {best_a, best_b};
}

namespace detail {

// The loading branch [a, ip]: the stress at or above half its peak up to the peak. Its mean
// strain rate is the rate rock labs report; its mean F1/F2 says whether the specimen was in
// equilibrium while it was loaded (a warning when not).
void LoadingBranch(const AnalysisOptions& analysis, std::size_t ip, ReduceResult& r) {
  std::size_t a = ip;
  while (a > 0 && r.stress[a - 1] >= 0.5 * r.stress[ip]) --a;
  double rate = 0.0, ratio = 0.0;
  std::size_t ratios = 0;
  for (std::size_t j = a; j <= ip; ++j) {
    rate += r.strain_rate[j];
    if (r.back_force[j] > 0.05 * r.back_force[ip] && r.back_force[ip] > 0) {
      ratio += r.front_force[j] / r.back_force[j];
      ++ratios;
    }
  }
  r.loading_start = r.time[a];
  r.strain_rate_mean_loading = rate / static_cast<double>(ip - a + 1);
  r.equilibrium_ratio_loading = ratios > 0 ? ratio / static_cast<double>(ratios) : 0.0;
  r.equilibrium_ok =
      ratios > 0 && std::abs(r.equilibrium_ratio_loading - 1.0) <= analysis.equilibrium_tolerance;
  if (!r.equilibrium_ok) {
    r.warnings.push_back(
        fmt::format("the specimen is not in equilibrium while loaded: F1/F2 averages {:.3g} from "
                    "half the peak to the peak (tolerance "
                    "+-{:.2g}); the 1-wave stress reads the back face only (check the pulse "
                    "windows, the gauge distances and the bars)",
                    r.equilibrium_ratio_loading, analysis.equilibrium_tolerance));
  }
}

// W = E A c0 integral eps^2 dt of each face wave (trapezoidal, from the window's start), over the
// window and up to the (fractional) peak sample; the specimen's share W_i - W_r - W_t.
void WaveEnergies(const ShpbConfig& config, double dt, double peak, ReduceResult& r) {
  const BarOptions bar_i = config.bars.Incident(), bar_t = config.bars.Transmitted();
  const double k_i = bar_i.AxialStiffness() * bar_i.WaveSpeed() * dt;
  const double k_t = bar_t.AxialStiffness() * bar_t.WaveSpeed() * dt;
  // Sum of eps^2 over samples [0, upto], trapezoidal, the last part interval to the fractional
  // `upto` with eps linear in it (a peak a sample early or late moves a fast test's energy by %).
  const auto squares = [&](const std::vector<double>& e, double upto) {
    if (e.empty()) return 0.0;
    upto = std::clamp(upto, 0.0, static_cast<double>(e.size() - 1));
    const auto whole = static_cast<std::size_t>(upto);
    double sum = 0.0;
    for (std::size_t j = 1; j <= whole; ++j) sum += 0.5 * (e[j - 1] * e[j - 1] + e[j] * e[j]);
    const double f = upto - static_cast<double>(whole);
    if (f > 0.0) {
      const double at = (1.0 - f) * e[whole] + f * e[whole + 1];
      sum += 0.5 * f * (e[whole] * e[whole] + at * at);
    }
    return sum;
  };
  const double all = static_cast<double>(r.time.size());
  r.energy_incident = k_i * squares(r.incident, all);
  r.energy_reflected = k_i * squares(r.reflected, all);
  r.energy_transmitted = k_t * squares(r.transmitted, all);
  r.energy_absorbed = r.energy_incident - r.energy_reflected - r.energy_transmitted;
  r.energy_absorbed_to_peak = k_i * (squares(r.incident, peak) - squares(r.reflected, peak)) -
                              k_t * squares(r.transmitted, peak);
  r.specific_energy_to_peak = r.energy_absorbed_to_peak / config.specimen.Volume();
}

// 1D wave theory, each face on its own bar: F1 = (E A)_i (eps_i + eps_r), F2 = (E A)_t eps_t,
// v1 = c_i (eps_i - eps_r), v2 = c_t eps_t. The 1-wave and 2-wave rates take F1 = F2 to
// eliminate the transmitted or the reflected wave: with m = (E A)_t / (E A)_i,
// 1-wave l e' = -2 c_i eps_r + (m c_i - c_t) eps_t, 2-wave l e' = 2 c_i eps_i - (m c_i + c_t)
// eps_t (-2 c0 eps_r and 2 c0 (eps_i - eps_t) for one bar material).
void SpecimenHistories(const ShpbConfig& config, double t_face0, double dt, ReduceResult& r) {
  const BarOptions bar_i = config.bars.Incident(), bar_t = config.bars.Transmitted();
  const double c0 = bar_i.WaveSpeed(), ct = bar_t.WaveSpeed();
  const double ea_i = bar_i.AxialStiffness(), ea_t = bar_t.AxialStiffness();
  const double m = ea_t / ea_i;
  const double per_force = config.specimen.StressPerForce();
  const double l = config.specimen.GaugeLength();
  const std::size_t window = r.incident.size();
  for (auto* v :
       {&r.time, &r.front_force, &r.back_force, &r.stress_1wave, &r.stress_2wave, &r.stress_3wave,
        &r.strain_rate_1wave, &r.strain_rate_2wave, &r.strain_rate_3wave})
    v->resize(window);
  for (std::size_t j = 0; j < window; ++j) {
    r.time[j] = t_face0 + static_cast<double>(j) * dt;
    r.front_force[j] = ea_i * (r.incident[j] + r.reflected[j]);
    r.back_force[j] = ea_t * r.transmitted[j];
    r.stress_1wave[j] = per_force * r.back_force[j];
    r.stress_2wave[j] = per_force * r.front_force[j];
    r.stress_3wave[j] = 0.5 * per_force * (r.front_force[j] + r.back_force[j]);
    r.strain_rate_1wave[j] = (-2.0 * c0 * r.reflected[j] + (m * c0 - ct) * r.transmitted[j]) / l;
    r.strain_rate_2wave[j] = (2.0 * c0 * r.incident[j] - (m * c0 + ct) * r.transmitted[j]) / l;
    r.strain_rate_3wave[j] = (c0 * (r.incident[j] - r.reflected[j]) - ct * r.transmitted[j]) / l;
  }
  const WaveAnalysis stress = config.analysis.stress, rate = config.analysis.strain_rate;
  r.stress = stress == WaveAnalysis::kOneWave   ? r.stress_1wave
             : stress == WaveAnalysis::kTwoWave ? r.stress_2wave
                                                : r.stress_3wave;
  r.strain_rate = rate == WaveAnalysis::kOneWave   ? r.strain_rate_1wave
                  : rate == WaveAnalysis::kTwoWave ? r.strain_rate_2wave
                                                   : r.strain_rate_3wave;
  r.strain.assign(window, 0.0);
  for (std::size_t j = 1; j < window; ++j) {
    r.strain[j] = r.strain[j - 1] + 0.5 * dt * (r.strain_rate[j - 1] + r.strain_rate[j]);
  }
}

// What the dispersion corrections did to the peak: the same stress from waves moved at c0.
double DispersionPeakChange(const ShpbConfig& config,
                            const std::array<std::vector<double>, 3>& plain,
                            const std::vector<double>& stress) {
  const double ea_i = config.bars.Incident().AxialStiffness();
  const double ea_t = config.bars.Transmitted().AxialStiffness();
  const double per_force = config.specimen.StressPerForce();
  const WaveAnalysis analysis = config.analysis.stress;
  double top = 0.0, top_plain = 0.0;
  for (std::size_t j = 0; j < stress.size(); ++j) {
    const double f1 = ea_i * (plain[0][j] + plain[1][j]), f2 = ea_t * plain[2][j];
    const double s_plain = per_force * (analysis == WaveAnalysis::kOneWave   ? f2
                                        : analysis == WaveAnalysis::kTwoWave ? f1
                                                                             : 0.5 * (f1 + f2));
    top = std::max(top, stress[j]);
    top_plain = std::max(top_plain, s_plain);
  }
  return top_plain > 0 ? top / top_plain - 1.0 : 0.0;
}

}  // namespace detail
}  // namespace rocklab::shpb
