// Writing what the SHPB module computes: summary.json, history CSVs and the figures the thesis
// shows (raw signals with pulse windows, stress and strain rate against time, stress against
// strain, front and back forces).
#pragma once

#include <nlohmann/json.hpp>

#include "core/csv.hpp"
#include "core/output_folder.hpp"
#include "shpb/config.hpp"
#include "shpb/record.hpp"
#include "shpb/reduce.hpp"
#include "shpb/static_analysis.hpp"
#include "shpb/virtual_bar.hpp"

namespace rocklab::shpb {

// Scalar results in SI units, keys ending in their unit.
nlohmann::json ReductionSummary(const ReduceResult& result, const ShpbConfig& config);

// summary.json, history.csv (time_s, stress_Pa, strain, strain_rate_per_s, front_force_N,
// back_force_N, and the stress and rate of each analysis), waves.csv (the face strains) and
// signals.png, stress_strain_rate.png, stress_strain.png, forces.png.
void WriteReduction(const core::OutputFolder& out, const ShpbConfig& config,
                    const BarRecord& record, const ReduceResult& result);

// The columns of signals.csv: time_s, then incident and transmitted, or each gauge's.
std::vector<core::CsvOutColumn> SignalColumns(const VirtualTest& test);

// signals.csv (what `shpb reduce` reads), truth.csv, shpb.toml (a reduce config for them),
// summary.json (the true peak, plateau rate and strain at peak) and signals.png.
void WriteVirtualTest(const core::OutputFolder& out, const SynthConfig& config,
                      const VirtualTest& test);

// The truth's scalars by the same definitions as the reduction (peak, strain at peak, rate
// plateau at `plateau_fraction` of the largest rate before the peak).
nlohmann::json TruthSummary(const VirtualTest& test, const SynthConfig& config,
                            double plateau_fraction = 0.9);

// summary.json, history.csv and stress_strain.png of a static test.
void WriteUct(const core::OutputFolder& out, const StaticConfig& config, const UctResult& result);
void WriteBdt(const core::OutputFolder& out, const StaticConfig& config, const BdtResult& result);

}  // namespace rocklab::shpb
