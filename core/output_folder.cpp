#include "core/output_folder.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <system_error>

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

std::filesystem::path Resolved(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path r =
      std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return ec ? std::filesystem::absolute(path).lexically_normal() : r;
}

// True when `inner` is `outer` or lies below it (both resolved).
bool Within(const std::filesystem::path& inner, const std::filesystem::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // the empty element of a trailing slash
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

}  // namespace

void CheckOutputApart(const std::filesystem::path& out,
                      const std::vector<std::filesystem::path>& inputs) {
  const std::filesystem::path o = Resolved(out);
  for (const auto& input : inputs) {
    if (input.empty()) continue;
    const std::filesystem::path in = Resolved(input);
    std::string what;
    if (in == o) {
      what = fmt::format("--out {} is the input {}", out.string(), input.string());
    } else if (Within(in, o)) {
      what =
          fmt::format("--out {} holds the input {} (--force would delete it with the old folder)",
                      out.string(), input.string());
    } else if (std::filesystem::is_directory(in) && Within(o, in)) {
      what = fmt::format("--out {} lies inside the input folder {}", out.string(), input.string());
    } else {
      continue;
    }
    throw InputError(Error{Location{out.string(), 0, 0, "--out"}, what,
                           "a result folder apart from the run's inputs"});
  }
}

FileLock LockFolder(const std::filesystem::path& folder) {
  const std::filesystem::path lock_path = FolderLockPath(folder);
  if (!lock_path.parent_path().empty()) {
    std::error_code ec;
    std::filesystem::create_directories(lock_path.parent_path(), ec);
  }
  std::string holder;
  std::optional<FileLock> lock = FileLock::TryAcquire(FolderLockPath(folder), &holder);
  if (!lock) {
    throw InputError(Error{Location{folder.string(), 0, 0, "--out"},
                           fmt::format("the folder is being written by {}", holder),
                           "another folder, or wait until that run ends"});
  }
  return std::move(*lock);
}

OutputFolder OutputFolder::Begin(const std::filesystem::path& final_path, bool force,
                                 const std::vector<std::filesystem::path>& inputs) {
  if (final_path.empty()) {
    throw InputError(Error{Location{{}, 0, 0, "--out"}, "--out is empty", "a folder name"});
  }
  const std::filesystem::path target = final_path.lexically_normal();
  const std::string shown = final_path.string();
  CheckOutputApart(final_path, inputs);
  if (std::filesystem::exists(target)) {
    if (!std::filesystem::is_directory(target)) {
      throw InputError(
          Error{Location{shown, 0, 0, {}}, "the output path is a file",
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
  FileLock lock = LockFolder(target);
  RemoveStaleStaging(target);
  std::filesystem::path staging = PartialName(target);
  std::error_code ec;
  std::filesystem::create_directory(staging, ec);
  if (ec) {
    throw RuntimeFailure(fmt::format("cannot create {}: {}", staging.string(), ec.message()));
  }
  return OutputFolder(target, staging, force, std::move(lock));
}

OutputFolder::OutputFolder(std::filesystem::path final_path, std::filesystem::path staging,
                           bool force, FileLock lock)
    : final_(std::move(final_path)),
      staging_(std::move(staging)),
      force_(force),
      lock_(std::move(lock)) {}

OutputFolder::OutputFolder(OutputFolder&& other) noexcept
    : final_(std::move(other.final_)),
      staging_(std::move(other.staging_)),
      force_(other.force_),
      committed_(other.committed_),
      lock_(std::move(other.lock_)) {
  other.committed_ = true;  // the moved-from object owns nothing
  other.lock_.reset();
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
      committed_ = true;  // the results stay where the message says
      throw RuntimeFailure(fmt::format("{} appeared while the run was writing; results kept in {}",
                                       final_.string(), staging_.string()));
    }
    old = PartialName(final_);
    std::filesystem::rename(final_, old, ec);
    if (ec) {
      throw RuntimeFailure(
          fmt::format("cannot move the old {} aside: {}", final_.string(), ec.message()));
    }
  }
  std::filesystem::rename(staging_, final_, ec);
  if (ec) {
    throw RuntimeFailure(fmt::format("cannot rename {} to {}: {}", staging_.string(),
                                     final_.string(), ec.message()));
  }
  committed_ = true;
  if (!old.empty()) std::filesystem::remove_all(old, ec);
  lock_.reset();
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
