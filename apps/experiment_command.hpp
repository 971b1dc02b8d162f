// `rocklab experiment` (a dynamic test's gauge record and frame sequence joined on one clock) and
// `rocklab synth experiment` (a virtual experiment: a virtual-bar record and a speckle sequence of
// the same specimen, consistent in time, with a crack at a known time).
#pragma once

#include "apps/app_context.hpp"

namespace rocklab::apps {

void RegisterExperiment(CLI::App& app, AppContext& context);
void RegisterSynthExperiment(CLI::App& synth, AppContext& context);

}  // namespace rocklab::apps
