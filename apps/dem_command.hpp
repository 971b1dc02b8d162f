// `rocklab dem run`.
#pragma once

#include "apps/app_context.hpp"

namespace rocklab::apps {

void RegisterDem(CLI::App& app, AppContext& context);

}  // namespace rocklab::apps
