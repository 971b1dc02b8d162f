// What every subcommand shares: the global flags and the terminal-facing progress and log.
//
// Subcommands are registered by one Register* function each (apps/<module>_command.cpp), which
// parses its own options with CLI11, loads its config through core, calls its library and
// writes the outputs. Only apps/ writes to the terminal.
#pragma once

#include <memory>

#include <CLI/CLI.hpp>

#include "core/progress.hpp"

namespace rocklab::apps {

struct AppContext {
  bool quiet = false;   // --quiet: no progress output
  bool force = false;   // --force: replace an existing output folder

  // Progress rendered on stderr: a bar on a terminal, plain lines otherwise, none when quiet.
  std::unique_ptr<core::Progress> MakeProgress() const;
};

}  // namespace rocklab::apps
