#include "dic/codecs.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "core/error.hpp"

namespace rocklab::dic {

namespace {

constexpr const char* kModuleFile = "librocklab_codecs.so";

}  // namespace

std::vector<std::string> CodecsPlaces() {
  std::vector<std::string> places;
  if (const char* env = std::getenv("ROCKLAB_CODECS"); env != nullptr && *env != '\0')
    places.emplace_back(env);
  Dl_info self{};
  if (dladdr(reinterpret_cast<const void*>(&TheCodecs), &self) != 0 && self.dli_fname != nullptr) {
    const std::filesystem::path folder = std::filesystem::path(self.dli_fname).parent_path();
    places.push_back((folder / kModuleFile).string());
    places.push_back((folder / ROCKLAB_CODECS_FROM_BINDIR).lexically_normal().string());
  }
  places.emplace_back(ROCKLAB_CODECS_BUILD_PATH);
  return places;
}

const Codecs* LoadCodecs(const std::vector<std::string>& places) {
  std::string tried;
  for (const std::string& place : places) {
    if (!std::filesystem::exists(place)) {
      tried += fmt::format("\n  {}: no such file", place);
      continue;
    }
    void* module = dlopen(place.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (module == nullptr) {
      tried += fmt::format("\n  {}: {}", place, dlerror());
      continue;
    }
    using Table = const Codecs* (*)();
    if (auto table = reinterpret_cast<Table>(dlsym(module, kCodecsSymbol))) return table();
    tried += fmt::format("\n  {}: no symbol {}", place, kCodecsSymbol);
  }
  throw core::RuntimeFailure(fmt::format(
      "cannot load the image and video readers ({}; ROCKLAB_CODECS names it elsewhere):{}",
      kModuleFile, tried));
}

const Codecs& TheCodecs() {
  static std::once_flag once;
  static const Codecs* codecs = nullptr;
  std::call_once(once, [] { codecs = LoadCodecs(CodecsPlaces()); });
  return *codecs;
}

}  // namespace rocklab::dic
