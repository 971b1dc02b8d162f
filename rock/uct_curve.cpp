#include "rock/uct_curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rocklab::rock {

namespace {

// Centred running mean of v[0..last] over 2 half + 1 samples (shorter at the ends).
std::vector<double> RunningMean(const std::vector<double>& v, std::size_t last, std::size_t half) {
  std::vector<double> out(last + 1);
  for (std::size_t i = 0; i <= last; ++i) {
    const std::size_t a = i > half ? i - half : 0;
    const std::size_t b = std::min(last, i + half);
    double sum = 0;
    for (std::size_t k = a; k <= b; ++k) sum += v[k];
    out[i] = sum / static_cast<double>(b - a + 1);
  }
  return out;
}

}  // namespace

WindowFit WindowSlope(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& stress, std::size_t last, double lo, double hi) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i <= last; ++i) {
    if (stress[i] < lo || stress[i] > hi) continue;
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
    ++n;
  }
  WindowFit f;
  f.points = n;
  const double dn = static_cast<double>(n);
  const double den = dn * sxx - sx * sx;
  if (n >= 2 && den != 0) f.slope = (dn * sxy - sx * sy) / den;
  return f;
}

void RequireWindowPoints(const WindowFit& f, const char* what, double lo, double hi) {
  if (f.points < 3) {
    throw core::InputError(
        core::Error{core::Location{},
                    fmt::format("only {} samples between {:.4g} and {:.4g} MPa for {}", f.points,
                                lo * 1e-6, hi * 1e-6, what),
                    "a denser record on the loading branch, or a wider analysis range"});
  }
}

std::size_t LoadingPeak(const std::vector<double>& stress, const char* test) {
  const auto ip =
      static_cast<std::size_t>(std::max_element(stress.begin(), stress.end()) - stress.begin());
  if (stress.size() < 10) {
    throw core::InputError(core::Error{core::Location{},
                                       fmt::format("{} record of {} samples", test, stress.size()),
                                       "at least 10 samples"});
  }
  if (ip < 5) {
    throw core::InputError(
        core::Error{core::Location{}, fmt::format("the {} load peaks at sample {}", test, ip),
                    "a loading branch (check data.compression_positive and the columns)"});
  }
  return ip;
}

namespace {

// The moduli and Poisson's ratio: the tangent modulus at half the peak, the secant to the first
// crossing of half the peak, the average modulus and nu over the linear range.
void Moduli(const CurveWindows& a, std::size_t ip, UctCurve& r) {
  const std::vector<double>& s = r.stress;
  const std::vector<double>& ax = r.axial_strain;
  const double p = r.peak_stress;
  const double tlo = (0.5 - 0.5 * a.tangent_width) * p, thi = (0.5 + 0.5 * a.tangent_width) * p;
  const WindowFit tangent = WindowSlope(ax, s, s, ip, tlo, thi);
  RequireWindowPoints(tangent, "the tangent modulus", tlo, thi);
  r.tangent_modulus = tangent.slope;
  std::size_t k = 1;
  while (k < ip && s[k] < 0.5 * p) ++k;
  const double f = (0.5 * p - s[k - 1]) / (s[k] - s[k - 1]);
  const double e50 = ax[k - 1] + f * (ax[k] - ax[k - 1]);
  r.secant_modulus = 0.5 * p / e50;
  const double llo = a.linear_range[0] * p, lhi = a.linear_range[1] * p;
  const WindowFit average = WindowSlope(ax, s, s, ip, llo, lhi);
  RequireWindowPoints(average, "the average modulus", llo, lhi);
  r.average_modulus = average.slope;
  r.poisson_ratio = -WindowSlope(ax, r.lateral_strain, s, ip, llo, lhi).slope;
}

// Crack initiation: where eps_cv (its running mean `ecv`) leaves its linear-range level (by 3 x
// its scatter there, at least 2e-7) for the last time before the crack damage (sample `limit`).
void CrackInitiation(const CurveWindows& a, std::size_t ip, std::size_t limit,
                     const std::vector<double>& ecv, UctCurve& r) {
  const std::vector<double>& s = r.stress;
  const double llo = a.linear_range[0] * r.peak_stress, lhi = a.linear_range[1] * r.peak_stress;
  double mean = 0, count = 0;
  for (std::size_t i = 0; i <= ip; ++i) {
    if (s[i] >= llo && s[i] <= lhi) {
      mean += ecv[i];
      count += 1;
    }
  }
  mean /= count;
  double var = 0;
  for (std::size_t i = 0; i <= ip; ++i) {
    if (s[i] >= llo && s[i] <= lhi) var += std::pow(ecv[i] - mean, 2);
  }
  const double tol = std::max(3.0 * std::sqrt(var / count), 2e-7);
  std::optional<std::size_t> ci;
  for (std::size_t i = limit + 1; i-- > 0;) {
    if (s[i] < lhi) break;
    if (ecv[i] >= mean - tol) {
      ci = i;
      break;
    }
  }
  if (!ci) {
    // Dilatancy began inside the linear range: scan from its start instead.
    for (std::size_t i = 0; i <= limit; ++i) {
      if (s[i] >= llo && ecv[i] < mean - tol) {
        ci = i;
        break;
      }
    }
    r.notes.push_back(
        "crack volumetric strain departs inside analysis.linear_range: narrow it for a better E "
        "and nu");
  }
  if (ci && *ci < limit) r.crack_initiation_stress = s[*ci];
}

}  // namespace

UctCurve AnalyseUctCurve(std::vector<double> stress, std::vector<double> axial,
                         std::vector<double> lateral, const CurveWindows& a) {
  UctCurve r;
  const std::size_t n = stress.size();
  r.stress = std::move(stress);
  r.axial_strain = std::move(axial);
  r.lateral_strain = std::move(lateral);
  const std::vector<double>& s = r.stress;
  const std::vector<double>& ax = r.axial_strain;
  const std::size_t ip = LoadingPeak(s, "uct");
  r.peak_stress = s[ip];
  r.strain_at_peak = ax[ip];
  const double p = r.peak_stress;
  Moduli(a, ip, r);
  r.volumetric_strain.resize(n);
  r.crack_volumetric_strain.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    r.volumetric_strain[i] = ax[i] + 2.0 * r.lateral_strain[i];
    r.crack_volumetric_strain[i] =
        r.volumetric_strain[i] - (1.0 - 2.0 * r.poisson_ratio) * s[i] / r.average_modulus;
  }
  // Gauge noise moves a maximum and a threshold crossing: both are found on running means over
  // the samples within 1 % of the peak stress on either side.
  std::size_t half = 0;
  while (half < ip / 4 && s[ip / 2 + half] - s[ip / 2] < 0.01 * p) ++half;
  const std::vector<double> ev = RunningMean(r.volumetric_strain, ip, half);
  const std::vector<double> ecv = RunningMean(r.crack_volumetric_strain, ip, half);
  // Crack damage: the volumetric strain's reversal on the loading branch.
  const auto iv = static_cast<std::size_t>(std::max_element(ev.begin(), ev.end()) - ev.begin());
  if (iv < ip) {
    r.crack_damage_stress = s[iv];
  } else {
    r.notes.push_back(
        "the volumetric strain does not reverse before the peak: no crack-damage stress");
  }
  CrackInitiation(a, ip, r.crack_damage_stress ? iv : ip, ecv, r);
  return r;
}

}  // namespace rocklab::rock
