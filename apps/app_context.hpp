// What every subcommand shares: the global flags and the terminal-facing progress and log.
//
// Subcommands are registered by one Register* function each (apps/<module>_command.cpp), which
// parses its own options with CLI11, loads its config through core, calls its library and
// writes the outputs. Only apps/ writes to the terminal.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "core/progress.hpp"

namespace rocklab::apps {

struct AppContext {
  bool quiet = false;       // --quiet: no progress output
  bool force = false;       // --force: replace an existing output folder
  bool allow_long = false;  // --allow-long: run past the step and CPU-time limits of a DEM run
  int threads = 0;          // --threads: the parallel work's threads (0: the machine's)

  // Progress rendered on stderr: a bar on a terminal, plain lines otherwise, none when quiet.
  std::unique_ptr<core::Progress> MakeProgress() const;
};

// The arguments of a command that reads one config and writes one result folder.
struct ConfigArgs {
  std::string config;  // the config file (TOML, or a format the command reads directly)
  std::string out;     // the result folder
};

// Adds `parent name CONFIG --out DIR`, which calls `run` with the parsed arguments. Global flags
// (--quiet, --force) are accepted after the subcommand too.
CLI::App* AddConfigCommand(CLI::App& parent, const std::string& name, const std::string& help,
                           const std::string& config_help,
                           std::function<void(const ConfigArgs&)> run);

}  // namespace rocklab::apps
