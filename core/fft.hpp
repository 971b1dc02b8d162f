// Real-signal FFT for spectral work (dispersion correction, filtering).
//
// A thin wrapper over Eigen's FFT module (kissfft back end, mixed radix): ForwardReal gives the
// n/2 + 1 non-negative-frequency bins of a real signal of length n (bin k at k / (n dt) Hz),
// InverseReal the real signal back. Sizes with only small prime factors are fast; NiceFftSize
// rounds a length up to the next 2^a 3^b 5^c.
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace rocklab::core {

std::vector<std::complex<double>> ForwardReal(std::span<const double> signal);
// `n` is the length of the real signal the bins came from (even or odd).
std::vector<double> InverseReal(std::span<const std::complex<double>> bins, std::size_t n);
// The smallest 2^a 3^b 5^c >= n.
std::size_t NiceFftSize(std::size_t n);

}  // namespace rocklab::core
