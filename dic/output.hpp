// What `rocklab dic track` writes, as a library call: fields.h5 (layout in docs/dic.md),
// gauges.csv, summary.json and the field overlays.
#pragma once

#include <nlohmann/json.hpp>

#include "core/output_folder.hpp"
#include "core/progress.hpp"
#include "dic/config.hpp"
#include "dic/crack.hpp"
#include "dic/sequence.hpp"
#include "dic/tracker.hpp"

namespace rocklab::dic {

// A track's fields, its crack onset and the results of its summary.json.
struct TrackOutcome {
  TrackResult track;
  CrackResult crack;
  nlohmann::json results;
};

// Tracks the sequence, finds the crack onset and writes every output file into `out` (not
// committed): what `rocklab dic track` does between reading the config and printing.
TrackOutcome TrackAndWrite(const DicConfig& config, const Sequence& sequence,
                           const core::OutputFolder& out, core::Progress& progress);

// fields.h5: positions, displacements (px, and mm with images.pixel_size), strains in the
// configured measure, uncertainties, noise, ZNCC, validity, status, crack flags, frame times.
void WriteFields(const core::OutputFolder& out, const DicConfig& config, const Sequence& sequence,
                 const TrackResult& r, const CrackResult& crack);

// summary.json's results: frames, points, valid fraction, mean ZNCC, reference updates, onset.
nlohmann::json TrackResults(const Sequence& sequence, const TrackResult& r,
                            const CrackResult& crack);

}  // namespace rocklab::dic
