// `rocklab dic track` and `rocklab synth speckle`.
#pragma once

#include "apps/app_context.hpp"

namespace rocklab::apps {

void RegisterDic(CLI::App& app, AppContext& context);

void RegisterSynthSpeckle(CLI::App& synth, AppContext& context);

}  // namespace rocklab::apps
