// Value codecs of the config schema (core/config.hpp): each C++ value type a key may hold, read
// from its TOML node with a message for a wrong one, written as JSON for the echo, named for the
// docs; and the parsed document they read from.
#pragma once

#include <toml++/toml.h>

#include <array>
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/enum_names.hpp"
#include "core/error.hpp"

namespace rocklab::core {

// A parsed TOML document, with the name used in messages and the folder that relative paths in
// it are resolved against.
class ConfigDocument {
 public:
  // Reads and parses a file; a missing file or a syntax error is an InputError with the line.
  static ConfigDocument Load(const std::filesystem::path& path);
  // Parses text; `name` stands for the file in messages, `base_dir` resolves relative paths.
  static ConfigDocument Parse(std::string_view text, std::string name,
                              std::filesystem::path base_dir = ".");

  const toml::table& root() const { return *root_; }
  const std::string& name() const { return name_; }
  const std::filesystem::path& base_dir() const { return base_dir_; }

 private:
  std::shared_ptr<const toml::table> root_;
  std::string name_;
  std::filesystem::path base_dir_;
};

// ---------------------------------------------------------------------------------------------
// Value codecs: TOML node <-> C++ value, JSON for the echo, a type name for the docs.

struct DecodeContext {
  const ConfigDocument* doc = nullptr;
};

// The text of a node for messages: 12.5, "abc", [1, 2], { ... }.
std::string NodeText(const toml::node& node);
// Where a node is: the document name and the node's line.
Location NodeLocation(const ConfigDocument& doc, const toml::node& node, std::string key);

template <class V>
struct ValueCodec;

template <class V>
concept Codec = requires {
  ValueCodec<V>::TypeName();
};

template <>
struct ValueCodec<bool> {
  static std::optional<std::string> Decode(const toml::node& n, bool& out, const DecodeContext&);
  static nlohmann::json Encode(bool v) { return v; }
  static std::string TypeName() { return "boolean"; }
};

template <>
struct ValueCodec<double> {
  static std::optional<std::string> Decode(const toml::node& n, double& out, const DecodeContext&);
  static nlohmann::json Encode(double v) { return v; }
  static std::string TypeName() { return "number"; }
};

template <>
struct ValueCodec<std::int64_t> {
  static std::optional<std::string> Decode(const toml::node& n, std::int64_t& out,
                                           const DecodeContext&);
  static nlohmann::json Encode(std::int64_t v) { return v; }
  static std::string TypeName() { return "integer"; }
};

// Every other integer type goes through int64 with a range check.
template <std::integral I>
requires(!std::same_as<I, bool> && !std::same_as<I, std::int64_t>) struct ValueCodec<I> {
  static std::optional<std::string> Decode(const toml::node& n, I& out, const DecodeContext& c) {
    std::int64_t wide = 0;
    if (auto err = ValueCodec<std::int64_t>::Decode(n, wide, c)) return err;
    if (!std::in_range<I>(wide)) {
      return "expected an integer between " + std::to_string(std::numeric_limits<I>::min()) +
             " and " + std::to_string(std::numeric_limits<I>::max());
    }
    out = static_cast<I>(wide);
    return std::nullopt;
  }
  static nlohmann::json Encode(I v) { return v; }
  static std::string TypeName() { return "integer"; }
};

template <>
struct ValueCodec<std::string> {
  static std::optional<std::string> Decode(const toml::node& n, std::string& out,
                                           const DecodeContext&);
  static nlohmann::json Encode(const std::string& v) { return v; }
  static std::string TypeName() { return "string"; }
};

// A path; relative paths are resolved against the folder of the config file.
template <>
struct ValueCodec<std::filesystem::path> {
  static std::optional<std::string> Decode(const toml::node& n, std::filesystem::path& out,
                                           const DecodeContext& c);
  static nlohmann::json Encode(const std::filesystem::path& v) { return v.string(); }
  static std::string TypeName() { return "path"; }
};

std::optional<std::string> DecodeEnumText(const toml::node& n, std::string& text);
std::string ChoicesMessage(std::string_view got, const std::vector<std::string>& choices);

template <NamedEnum E>
struct ValueCodec<E> {
  static std::optional<std::string> Decode(const toml::node& n, E& out, const DecodeContext&) {
    std::string text;
    if (auto err = DecodeEnumText(n, text)) return err;
    if (auto v = EnumFromString<E>(text)) {
      out = *v;
      return std::nullopt;
    }
    return ChoicesMessage(text, EnumChoices<E>());
  }
  static nlohmann::json Encode(E v) { return std::string(EnumToString(v)); }
  static std::string TypeName() {
    std::string out = "one of";
    for (const auto& c : EnumChoices<E>()) out += " \"" + c + "\"";
    return out;
  }
};

template <Codec X>
struct ValueCodec<std::vector<X>> {
  static std::optional<std::string> Decode(const toml::node& n, std::vector<X>& out,
                                           const DecodeContext& c) {
    const toml::array* array = n.as_array();
    if (array == nullptr) return "expected an array of " + ValueCodec<X>::TypeName();
    std::vector<X> values(array->size());
    for (std::size_t i = 0; i < array->size(); ++i) {
      if (auto err = ValueCodec<X>::Decode(*array->get(i), values[i], c)) {
        return "element " + std::to_string(i) + ": " + *err;
      }
    }
    out = std::move(values);
    return std::nullopt;
  }
  static nlohmann::json Encode(const std::vector<X>& v) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& x : v) out.push_back(ValueCodec<X>::Encode(x));
    return out;
  }
  static std::string TypeName() { return "array of " + ValueCodec<X>::TypeName(); }
};

template <Codec X, std::size_t N>
struct ValueCodec<std::array<X, N>> {
  static std::optional<std::string> Decode(const toml::node& n, std::array<X, N>& out,
                                           const DecodeContext& c) {
    const toml::array* array = n.as_array();
    if (array == nullptr || array->size() != N) return "expected " + TypeName();
    std::array<X, N> values{};
    for (std::size_t i = 0; i < N; ++i) {
      if (auto err = ValueCodec<X>::Decode(*array->get(i), values[i], c)) {
        return "element " + std::to_string(i) + ": " + *err;
      }
    }
    out = values;
    return std::nullopt;
  }
  static nlohmann::json Encode(const std::array<X, N>& v) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& x : v) out.push_back(ValueCodec<X>::Encode(x));
    return out;
  }
  static std::string TypeName() {
    return "array of " + std::to_string(N) + " " + ValueCodec<X>::TypeName();
  }
};

// An optional value: absent means std::nullopt (the field's default).
template <Codec X>
struct ValueCodec<std::optional<X>> {
  static std::optional<std::string> Decode(const toml::node& n, std::optional<X>& out,
                                           const DecodeContext& c) {
    X value{};
    if (auto err = ValueCodec<X>::Decode(n, value, c)) return err;
    out = std::move(value);
    return std::nullopt;
  }
  static nlohmann::json Encode(const std::optional<X>& v) {
    return v ? ValueCodec<X>::Encode(*v) : nlohmann::json(nullptr);
  }
  static std::string TypeName() { return ValueCodec<X>::TypeName(); }
};

namespace internal {

// Range predicates over every number in a value (a scalar, an array, an optional).
template <class V>
void ForEachNumber(const V& v, const std::function<void(double)>& fn) {
  if constexpr (std::is_arithmetic_v<V> && !std::is_same_v<V, bool>) {
    fn(static_cast<double>(v));
  } else if constexpr (requires {
                         v.has_value();
                         *v;
                       }) {
    if (v.has_value()) ForEachNumber(*v, fn);
  } else if constexpr (requires {
                         v.begin();
                         v.end();
                       } &&
                       !std::is_same_v<V, std::string>) {
    for (const auto& x : v) ForEachNumber(x, fn);
  }
}

template <class V>
concept NumericValue = requires(const V& v) {
  ForEachNumber(v, [](double) {});
}
&&!std::is_same_v<V, std::string> && !std::is_same_v<V, bool>;

std::string FormatNumber(double v);

}  // namespace internal

}  // namespace rocklab::core
