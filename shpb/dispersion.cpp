#include "shpb/dispersion.hpp"

#include <cmath>
#include <complex>
#include <numbers>

#include "core/error.hpp"
#include "core/fft.hpp"

namespace rocklab::shpb {

double ModeShapeFactor(const PhaseVelocityTable& table, double x, ModeShape shape) {
  if (shape == ModeShape::kNone) return 1.0;
  const double m = table.ForceFactor(x);  // held at its cutoff value above it
  return shape == ModeShape::kSectionToGauge ? 1.0 / m : m;
}

std::vector<double> Propagate(std::span<const double> signal, double dt, double distance,
                              double grid_shift, const BarWave& bar, ModeShape shape) {
  ROCKLAB_CHECK(!signal.empty() && dt > 0 && bar.c0 > 0, "Propagate needs samples, dt and c0");
  const std::size_t n = signal.size();
  // Zero padding to twice the length keeps shifted content from wrapping onto the segment.
  std::size_t m = core::NiceFftSize(2 * n);
  if (m % 2 == 1) m = core::NiceFftSize(m + 1);
  std::vector<double> padded(m, 0.0);
  std::copy(signal.begin(), signal.end(), padded.begin());
  std::vector<std::complex<double>> bins = core::ForwardReal(padded);
  const double df = 1.0 / (static_cast<double>(m) * dt);
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const double f = static_cast<double>(k) * df;
    double c = bar.c0;
    if (bar.table != nullptr) c = bar.c0 * (*bar.table)(f * bar.radius / bar.c0);
    const double delay = distance / c - grid_shift;
    const double phase = -2.0 * std::numbers::pi * f * delay;
    const double gain =
        bar.table != nullptr ? ModeShapeFactor(*bar.table, f * bar.radius / bar.c0, shape) : 1.0;
    bins[k] *= gain * std::complex<double>(std::cos(phase), std::sin(phase));
  }
  // The Nyquist bin of an even length must stay real: keep its real part.
  bins.back() = std::complex<double>(bins.back().real(), 0.0);
  std::vector<double> out = core::InverseReal(bins, m);
  out.resize(n);
  return out;
}

}  // namespace rocklab::shpb
