#include "core/config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/input_file.hpp"
#include "core/suggest.hpp"

namespace rocklab::core {

namespace {
std::shared_ptr<const toml::table> ParseOrThrow(std::string_view text, const std::string& name) {
  try {
    return std::make_shared<const toml::table>(toml::parse(text, name));
  } catch (const toml::parse_error& e) {
    Location where{name, static_cast<int>(e.source().begin.line),
                   static_cast<int>(e.source().begin.column), {}};
    throw InputError(Error{where, "TOML syntax error", std::string(e.description())});
  }
}
}  // namespace

ConfigDocument ConfigDocument::Load(const std::filesystem::path& path) {
  const std::string text = ReadInputFile(path, "config file");
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  return Parse(text, path.string(), dir);
}

ConfigDocument ConfigDocument::Parse(std::string_view text, std::string name,
                                     std::filesystem::path base_dir) {
  ConfigDocument doc;
  doc.root_ = ParseOrThrow(text, name);
  doc.name_ = std::move(name);
  doc.base_dir_ = std::move(base_dir);
  return doc;
}

std::string NodeText(const toml::node& node) {
  std::ostringstream out;
  node.visit([&out](const auto& n) {
    if constexpr (toml::is_table<decltype(n)>) {
      out << "{ ... }";
    } else {
      out << toml::toml_formatter(n, toml::format_flags::none);
    }
  });
  std::string s = out.str();
  constexpr std::size_t kMax = 60;
  if (s.size() > kMax) s = s.substr(0, kMax - 3) + "...";
  return s;
}

Location NodeLocation(const ConfigDocument& doc, const toml::node& node, std::string key) {
  return Location{doc.name(), static_cast<int>(node.source().begin.line), 0, std::move(key)};
}

std::optional<std::string> ValueCodec<bool>::Decode(const toml::node& n, bool& out,
                                                    const DecodeContext&) {
  if (const auto* v = n.as_boolean()) {
    out = v->get();
    return std::nullopt;
  }
  return "expected true or false";
}

std::optional<std::string> ValueCodec<double>::Decode(const toml::node& n, double& out,
                                                      const DecodeContext&) {
  double value = 0.0;
  if (const auto* f = n.as_floating_point()) {
    value = f->get();
  } else if (const auto* i = n.as_integer()) {
    value = static_cast<double>(i->get());
  } else {
    return "expected a number";
  }
  if (!std::isfinite(value)) return "expected a finite number";
  out = value;
  return std::nullopt;
}

std::optional<std::string> ValueCodec<std::int64_t>::Decode(const toml::node& n,
                                                            std::int64_t& out,
                                                            const DecodeContext&) {
  if (const auto* i = n.as_integer()) {
    out = i->get();
    return std::nullopt;
  }
  if (const auto* f = n.as_floating_point()) {
    const double v = f->get();
    if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9.0e15) {
      out = static_cast<std::int64_t>(v);
      return std::nullopt;
    }
  }
  return "expected an integer";
}

std::optional<std::string> ValueCodec<std::string>::Decode(const toml::node& n, std::string& out,
                                                           const DecodeContext&) {
  if (const auto* s = n.as_string()) {
    out = s->get();
    return std::nullopt;
  }
  return "expected a string";
}

std::optional<std::string> ValueCodec<std::filesystem::path>::Decode(const toml::node& n,
                                                                     std::filesystem::path& out,
                                                                     const DecodeContext& c) {
  const auto* s = n.as_string();
  if (s == nullptr) return "expected a path (a string)";
  if (s->get().empty()) return "expected a non-empty path";
  std::filesystem::path p(s->get());
  if (p.is_relative() && c.doc != nullptr) p = c.doc->base_dir() / p;
  out = p.lexically_normal();
  return std::nullopt;
}

std::optional<std::string> DecodeEnumText(const toml::node& n, std::string& text) {
  if (const auto* s = n.as_string()) {
    text = s->get();
    return std::nullopt;
  }
  return "expected a string";
}

std::string ChoicesMessage(std::string_view got, const std::vector<std::string>& choices) {
  std::string out = "expected one of";
  for (const auto& c : choices) out += " \"" + c + "\"";
  if (auto near = ClosestName(got, choices)) out += "; did you mean \"" + *near + "\"?";
  return out;
}

std::string DottedKey(std::string_view prefix, std::string_view key) {
  if (prefix.empty()) return std::string(key);
  return std::string(prefix) + "." + std::string(key);
}

std::string TableLabel(std::string_view prefix) {
  if (prefix.empty()) return "the top level";
  return fmt::format("[{}]", prefix);
}

void TableChecker::Fail(std::string_view key, std::string what, std::string expected) {
  const std::string dotted = Dotted(key);
  Location where{doc_.name(), static_cast<int>(table_.source().begin.line), 0, dotted};
  if (const int line = LineOf(table_, key)) where.line = line;
  errors_.Add(where, std::move(what), std::move(expected));
}

std::string TableChecker::Dotted(std::string_view key) const { return DottedKey(prefix_, key); }

namespace internal {
std::string FormatNumber(double v) { return fmt::format("{}", v); }
}  // namespace internal

int LineOf(const toml::table& table, std::string_view key) {
  const auto node = table.at_path(key);
  return node ? static_cast<int>(node.node()->source().begin.line) : 0;
}

InputError LocatedIn(const InputError& e, const std::filesystem::path& config) {
  std::optional<ConfigDocument> doc;
  try {
    doc = ConfigDocument::Load(config);
  } catch (const InputError&) {
    // Not a TOML file (a LANL .raw): the file name alone.
  }
  std::vector<Error> errors = e.errors();
  for (Error& error : errors) {
    if (!error.where.file.empty()) continue;
    error.where.file = config.string();
    if (doc && error.where.line == 0 && !error.where.key.empty()) error.where.line = LineOf(doc->root(), error.where.key);
  }
  return InputError(std::move(errors));
}

}  // namespace rocklab::core
