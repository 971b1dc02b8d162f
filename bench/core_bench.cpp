// Costs of the core pieces every reduction pays: reading a bar record (1e6-row CSV), writing a
// history, HDF5 round trips of a DIC-sized field, and random draws for the DEM's grains.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/csv.hpp"
#include "core/hdf5_io.hpp"
#include "core/rng.hpp"

namespace {

std::string ScopeLikeCsv(std::size_t rows) {
  std::string text = "time_s,incident_V,transmitted_V\n";
  text.reserve(rows * 48);
  for (std::size_t i = 0; i < rows; ++i) {
    const double t = -2e-4 + 8e-8 * static_cast<double>(i);
    fmt::format_to(std::back_inserter(text), "{:.9e},{:.6e},{:.6e}\n", t, std::sin(t * 1e5) * 0.3,
                   std::cos(t * 1e5) * 0.01);
  }
  return text;
}

void BM_ParseCsv(benchmark::State& state) {
  const auto rows = static_cast<std::size_t>(state.range(0));
  const std::string text = ScopeLikeCsv(rows);
  for (auto _ : state) {
    auto table = rocklab::core::ParseCsv(text, "bench.csv");
    benchmark::DoNotOptimize(table.Column(1).data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_ParseCsv)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

std::filesystem::path BenchDir() {
  auto dir = std::filesystem::temp_directory_path() / fmt::format("rocklab-bench-{}", ::getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

void BM_WriteCsv(benchmark::State& state) {
  const auto rows = static_cast<std::size_t>(state.range(0));
  std::vector<double> t(rows), s(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    t[i] = 8e-8 * static_cast<double>(i);
    s[i] = 1.5e8 * std::sin(static_cast<double>(i) * 1e-4);
  }
  const auto dir = BenchDir();
  const std::vector<rocklab::core::CsvOutColumn> cols = {{"time_s", t}, {"stress_Pa", s}};
  for (auto _ : state) rocklab::core::WriteCsv(dir / "h.csv", cols);
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_WriteCsv)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_Hdf5Field(benchmark::State& state) {
  // One frame of a dense DIC field on a 1280 x 800 camera at step 1.
  const std::size_t rows = 800, cols = 1280;
  std::vector<double> field(rows * cols);
  for (std::size_t i = 0; i < field.size(); ++i)
    field[i] = 1e-3 * std::sin(static_cast<double>(i) * 1e-3);
  const auto dir = BenchDir();
  for (auto _ : state) {
    rocklab::core::H5Writer w(dir / "f.h5");
    w.Write<double>("/u_x", field, {rows, cols}, "m");
    w.Commit();
    rocklab::core::H5Reader r(dir / "f.h5");
    benchmark::DoNotOptimize(r.Read<double>("/u_x").data.data());
  }
  std::filesystem::remove_all(dir);
  state.SetBytesProcessed(state.iterations() *
                          static_cast<std::int64_t>(field.size() * sizeof(double)));
}
BENCHMARK(BM_Hdf5Field)->Unit(benchmark::kMillisecond);

void BM_RngWeibull(benchmark::State& state) {
  rocklab::core::Rng rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(rng.Weibull(12e6, 6.0));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RngWeibull);

void BM_RngStream(benchmark::State& state) {
  const rocklab::core::Rng root(1);
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(root.Stream("grain", i++).Next());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RngStream);

}  // namespace

BENCHMARK_MAIN();
