#include "core/output_folder.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <system_error>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/version.hpp"

namespace rocklab::core {

namespace {

// Removes staging folders of the same target left by processes that no longer run.
void RemoveStaleStaging(const std::filesystem::path& final_path) {
  const std::filesystem::path parent =
      final_path.parent_path().empty() ? std::filesystem::path(".") : final_path.parent_path();
  const std::string prefix = fmt::format(".{}.partial-", final_path.filename().string());
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with(prefix) || !entry.is_directory()) continue;
    long pid = 0;
    const char* first = name.data() + prefix.size();
    const auto [ptr, err] = std::from_chars(first, name.data() + name.size(), pid);
    if (err != std::errc() || ptr == first || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::filesystem::remove_all(entry.path(), ec);
    }
  }
}

}  // namespace

OutputFolder OutputFolder::Begin(const std::filesystem::path& final_path, bool force) {
  ROCKLAB_CHECK(!final_path.empty(), "OutputFolder needs a path");
  const std::filesystem::path target = final_path.lexically_normal();
  const std::string shown = final_path.string();
  if (std::filesystem::exists(target)) {
    if (!std::filesystem::is_directory(target)) {
      throw InputError(Error{Location{shown, 0, 0, {}}, "the output path is a file",
                             "a folder name that is free, or an existing result folder with --force"});
    }
    if (!force) {
      throw InputError(Error{Location{shown, 0, 0, {}}, "the output folder exists",
                             "a new folder name, or --force to replace it"});
    }
  }
  std::filesystem::path parent = target.parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) {
      throw RuntimeFailure(fmt::format("cannot create {}: {}", parent.string(), ec.message()));
    }
  }
  RemoveStaleStaging(target);
  std::filesystem::path staging = PartialName(target);
  std::error_code ec;
  std::filesystem::create_directory(staging, ec);
  if (ec) {
    throw RuntimeFailure(fmt::format("cannot create {}: {}", staging.string(), ec.message()));
  }
  return OutputFolder(target, staging, force);
}

OutputFolder::OutputFolder(std::filesystem::path final_path, std::filesystem::path staging,
                           bool force)
    : final_(std::move(final_path)), staging_(std::move(staging)), force_(force) {}

OutputFolder::OutputFolder(OutputFolder&& other) noexcept
    : final_(std::move(other.final_)),
      staging_(std::move(other.staging_)),
      force_(other.force_),
      committed_(other.committed_) {
  other.committed_ = true;  // the moved-from object owns nothing
}

OutputFolder::~OutputFolder() {
  if (!committed_ && !staging_.empty()) {
    std::error_code ignored;
    std::filesystem::remove_all(staging_, ignored);
  }
}

std::filesystem::path OutputFolder::File(std::string_view name) const {
  ROCKLAB_CHECK(!committed_, "OutputFolder::File after Commit");
  return staging_ / std::filesystem::path(name);
}

void OutputFolder::Commit() {
  ROCKLAB_CHECK(!committed_, "OutputFolder committed twice");
  std::error_code ec;
  std::filesystem::path old;
  if (std::filesystem::exists(final_)) {
    if (!force_) {
      throw RuntimeFailure(fmt::format("{} appeared while the run was writing; results kept in {}",
                                       final_.string(), staging_.string()));
    }
    old = PartialName(final_);
    std::filesystem::rename(final_, old, ec);
    if (ec) {
      throw RuntimeFailure(fmt::format("cannot move the old {} aside: {}", final_.string(),
                                       ec.message()));
    }
  }
  std::filesystem::rename(staging_, final_, ec);
  if (ec) {
    throw RuntimeFailure(fmt::format("cannot rename {} to {}: {}", staging_.string(),
                                     final_.string(), ec.message()));
  }
  committed_ = true;
  if (!old.empty()) std::filesystem::remove_all(old, ec);
}

void WriteJson(const std::filesystem::path& path, const nlohmann::json& value) {
  WriteFileAtomic(path, value.dump(2) + "\n");
}

void WriteSummary(const OutputFolder& folder, std::string_view command,
                  const nlohmann::json& results, const nlohmann::json& config) {
  nlohmann::json summary = nlohmann::json::object();
  summary["rocklab_version"] = std::string(kVersion);
  summary["command"] = std::string(command);
  summary["results"] = results;
  summary["config"] = config;
  WriteJson(folder.File("summary.json"), summary);
}

}  // namespace rocklab::core
