#include "apps/app_context.hpp"

#include <unistd.h>

#include <iostream>

#include "core/config.hpp"

namespace rocklab::apps {

std::unique_ptr<core::Progress> AppContext::MakeProgress() const {
  return std::make_unique<core::StreamProgress>(std::cerr,
                                                core::ChooseProgressStyle(STDERR_FILENO, quiet));
}

CLI::App* AddConfigCommand(CLI::App& parent, const std::string& name, const std::string& help,
                           const std::string& config_help,
                           std::function<void(const ConfigArgs&)> run) {
  auto args = std::make_shared<ConfigArgs>();
  CLI::App* cmd = parent.add_subcommand(name, help);
  cmd->fallthrough();
  cmd->add_option("config", args->config, config_help)->required();
  cmd->add_option("--out", args->out, "result folder")->required();
  cmd->callback([args, run = std::move(run)] {
    try {
      run(*args);
    } catch (const core::InputError& e) {
      throw core::LocatedIn(e, args->config);
    }
  });
  return cmd;
}

}  // namespace rocklab::apps
