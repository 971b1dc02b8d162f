#include "calibrate/overrides.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <sstream>

#include "core/config.hpp"
#include "core/error.hpp"

namespace rocklab::calibrate {

std::string OverrideScene(const std::filesystem::path& scene, const Overrides& values) {
  toml::table root = core::ConfigDocument::Load(scene).root();
  for (const auto& [key, value] : values) {
    toml::table* t = &root;
    std::size_t start = 0;
    for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
      const std::string part = key.substr(start, dot - start);
      toml::node* n = t->get(part);
      if (n == nullptr) {
        t->insert(part, toml::table{});
        n = t->get(part);
      }
      if (!n->is_table()) {
        throw core::InputError(
            core::Error{core::Location{scene.string(), 0, 0, key},
                        fmt::format("{} is a value in the scene, not a table", key.substr(0, dot)),
                        "a parameter key that names a number of the scene"});
      }
      t = n->as_table();
      start = dot + 1;
    }
    t->insert_or_assign(key.substr(start), value);
  }
  std::ostringstream text;
  text << toml::toml_formatter{root};
  return text.str();
}

}  // namespace rocklab::calibrate
