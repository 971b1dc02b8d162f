#include "core/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/input_file.hpp"
#include "core/suggest.hpp"

namespace rocklab::core {

namespace {
std::shared_ptr<const toml::table> ParseOrThrow(std::string_view text, const std::string& name) {
  try {
    return std::make_shared<const toml::table>(toml::parse(text, name));
  } catch (const toml::parse_error& e) {
    Location where{name,
                   static_cast<int>(e.source().begin.line),
                   static_cast<int>(e.source().begin.column),
                   {}};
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

std::optional<std::string> ValueCodec<std::int64_t>::Decode(const toml::node& n, std::int64_t& out,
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
    if (doc && error.where.line == 0 && !error.where.key.empty())
      error.where.line = LineOf(doc->root(), error.where.key);
  }
  return InputError(std::move(errors));
}

}  // namespace rocklab::core

namespace rocklab::core {

namespace {

std::string TomlKey(const std::string& key) {
  const bool bare = !key.empty() && std::all_of(key.begin(), key.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-';
  });
  return bare ? key : nlohmann::ordered_json(key).dump();  // a JSON string is a TOML basic string
}

// A scalar or inline array: numbers in their shortest exact form, floats always with a point or
// an exponent, strings with JSON's escapes (which TOML's basic strings share).
std::string TomlValue(const nlohmann::ordered_json& v) {
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::string text = fmt::format("{}", x);
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
  }
  if (v.is_array()) {
    std::string out = "[";
    for (const auto& e : v) out += (out.size() > 1 ? ", " : "") + TomlValue(e);
    return out + "]";
  }
  return v.dump();  // booleans, integers, strings
}

bool IsTableArray(const nlohmann::ordered_json& v) {
  return v.is_array() && !v.empty() &&
         std::all_of(v.begin(), v.end(),
                     [](const nlohmann::ordered_json& e) { return e.is_object(); });
}

// The keys of `table` under `path`: its values first, then its tables and arrays of tables.
void WriteTable(const nlohmann::ordered_json& table, const std::string& path, std::string& out) {
  for (const auto& [key, v] : table.items()) {
    if (!v.is_null() && !v.is_object() && !IsTableArray(v))
      out += TomlKey(key) + " = " + TomlValue(v) + "\n";
  }
  for (const auto& [key, v] : table.items()) {
    const std::string sub = path.empty() ? TomlKey(key) : path + "." + TomlKey(key);
    if (v.is_object()) {
      out += "\n[" + sub + "]\n";
      WriteTable(v, sub, out);
    } else if (IsTableArray(v)) {
      for (const auto& e : v) {
        out += "\n[[" + sub + "]]\n";
        WriteTable(e, sub, out);
      }
    }
  }
}

}  // namespace

void ShowKeys(nlohmann::ordered_json& written, const nlohmann::json& all,
              const std::vector<std::string_view>& shown) {
  for (const std::string_view key : shown) {
    std::string pointer = "/" + std::string(key);
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    ROCKLAB_CHECK(all.contains(nlohmann::json::json_pointer(pointer)),
                  "ShowKeys: no key " + std::string(key));
    written[nlohmann::ordered_json::json_pointer(pointer)] =
        all[nlohmann::json::json_pointer(pointer)];
  }
}

std::string JsonToToml(const nlohmann::ordered_json& object, std::string_view header) {
  ROCKLAB_CHECK(object.is_object(), "JsonToToml: a JSON object");
  std::ostringstream out;
  std::size_t at = 0;
  while (at < header.size()) {
    const std::size_t end = std::min(header.find('\n', at), header.size());
    out << "# " << header.substr(at, end - at) << '\n';
    at = end + 1;
  }
  std::string body;
  WriteTable(object, "", body);
  return out.str() + body;
}

}  // namespace rocklab::core
