// Result folders that appear complete or not at all.
//
// OutputFolder::Begin refuses an existing folder unless `force` is set, and creates a hidden
// staging folder beside it (".NAME.partial-PID-N"); every output file is written there, and
// Commit renames the staging folder to the final name (with `force`, the old folder is moved
// aside first and removed after). A run that throws leaves nothing: the destructor removes the
// staging folder. A run that is killed leaves only the hidden staging folder, which the next
// Begin for the same name removes when its process is gone.
//
// Begin also takes the folder's lock (".NAME.lock" beside it, core/file_lock.hpp) until the
// folder is committed or dropped, so that a second run to the same folder is refused at once,
// and refuses a folder that is, holds or lies inside one of the run's inputs (with --force the
// inputs would be deleted with the old folder).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/file_lock.hpp"

namespace rocklab::core {

class OutputFolder {
 public:
  // InputError when `final_path` is empty, exists and `force` is false, is a file, is being
  // written by another run, or is apart from none of `inputs` (CheckOutputApart).
  static OutputFolder Begin(const std::filesystem::path& final_path, bool force,
                            const std::vector<std::filesystem::path>& inputs = {});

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
  OutputFolder(std::filesystem::path final_path, std::filesystem::path staging, bool force,
               FileLock lock);
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool force_ = false;
  bool committed_ = false;
  std::optional<FileLock> lock_;
};

// InputError (key "--out") when `out` is one of `inputs`, holds one of them, or lies inside one
// that is a folder (a folder of frames, a calibration folder); symbolic links are resolved.
void CheckOutputApart(const std::filesystem::path& out,
                      const std::vector<std::filesystem::path>& inputs);

// InputError naming `holder` when the lock of `folder` is held; the lock otherwise.
FileLock LockFolder(const std::filesystem::path& folder);

// Writes summary.json into `folder`: {"rocklab_version", "command", "results", "config"} with
// `results` in SI units and `config` the effective configuration (defaults included).
void WriteSummary(const OutputFolder& folder, std::string_view command,
                  const nlohmann::json& results, const nlohmann::json& config);

// Writes pretty-printed JSON atomically.
void WriteJson(const std::filesystem::path& path, const nlohmann::json& value);

}  // namespace rocklab::core
