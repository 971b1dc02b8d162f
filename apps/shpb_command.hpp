// `rocklab shpb reduce`, `rocklab static uct|bdt` and `rocklab synth shpb`.
#pragma once

#include "apps/app_context.hpp"

namespace rocklab::apps {

void RegisterShpb(CLI::App& app, AppContext& context);
// `rocklab static uct|bdt`.
void RegisterStatic(CLI::App& app, AppContext& context);
// Adds `shpb` under an existing `synth` subcommand.
void RegisterSynthShpb(CLI::App& synth, AppContext& context);
// Adds `static` under `synth`.
void RegisterSynthStatic(CLI::App& synth, AppContext& context);

}  // namespace rocklab::apps
