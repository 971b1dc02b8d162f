// Result folders that appear complete or not at all.
//
// OutputFolder::Begin refuses an existing folder unless `force` is set, and creates a hidden
// staging folder beside it (".NAME.partial-PID-N"); every output file is written there, and
// Commit renames the staging folder to the final name (with `force`, the old folder is moved
// aside first and removed after). A run that throws leaves nothing: the destructor removes the
// staging folder. A run that is killed leaves only the hidden staging folder, which the next
// Begin for the same name removes when its process is gone.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace rocklab::core {

class OutputFolder {
 public:
  // InputError when `final_path` exists and `force` is false, or when it is a file.
  static OutputFolder Begin(const std::filesystem::path& final_path, bool force);

  OutputFolder(OutputFolder&& other) noexcept;
  OutputFolder& operator=(OutputFolder&&) = delete;
  OutputFolder(const OutputFolder&) = delete;
  ~OutputFolder();

  // Path of `name` inside the staging folder (where outputs are written until Commit).
  std::filesystem::path File(std::string_view name) const;
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  bool committed() const { return committed_; }
  void Commit();

 private:
  OutputFolder(std::filesystem::path final_path, std::filesystem::path staging, bool force);
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool force_ = false;
  bool committed_ = false;
};

// Writes summary.json into `folder`: {"rocklab_version", "command", "results", "config"} with
// `results` in SI units and `config` the effective configuration (defaults included).
void WriteSummary(const OutputFolder& folder, std::string_view command,
                  const nlohmann::json& results, const nlohmann::json& config);

// Writes pretty-printed JSON atomically.
void WriteJson(const std::filesystem::path& path, const nlohmann::json& value);

}  // namespace rocklab::core
