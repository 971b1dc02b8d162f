// `rocklab calibrate CONFIG --out DIR` and `rocklab calibrate --resume DIR`.
#pragma once

#include "apps/app_context.hpp"

namespace rocklab::apps {

void RegisterCalibrate(CLI::App& app, AppContext& context);

}  // namespace rocklab::apps
