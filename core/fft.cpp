#include "core/fft.hpp"

#include <unsupported/Eigen/FFT>

#include "core/error.hpp"

namespace rocklab::core {

std::vector<std::complex<double>> ForwardReal(std::span<const double> signal) {
  ROCKLAB_CHECK(!signal.empty(), "ForwardReal needs samples");
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> in(signal.begin(), signal.end());
  std::vector<std::complex<double>> out;
  fft.fwd(out, in);
  out.resize(signal.size() / 2 + 1);
  return out;
}

std::vector<double> InverseReal(std::span<const std::complex<double>> bins, std::size_t n) {
  ROCKLAB_CHECK(bins.size() == n / 2 + 1, "InverseReal needs n/2 + 1 bins");
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<std::complex<double>> in(bins.begin(), bins.end());
  std::vector<double> out;
  fft.inv(out, in, static_cast<Eigen::Index>(n));
  out.resize(n);
  return out;
}

std::size_t NiceFftSize(std::size_t n) {
  for (std::size_t m = std::max<std::size_t>(n, 1);; ++m) {
    std::size_t r = m;
    for (std::size_t p : {2u, 3u, 5u}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

}  // namespace rocklab::core
