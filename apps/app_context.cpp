#include "apps/app_context.hpp"

#include <unistd.h>

#include <iostream>

namespace rocklab::apps {

std::unique_ptr<core::Progress> AppContext::MakeProgress() const {
  return std::make_unique<core::StreamProgress>(
      std::cerr, core::ChooseProgressStyle(STDERR_FILENO, quiet));
}

}  // namespace rocklab::apps
