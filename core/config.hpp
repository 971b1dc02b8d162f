// TOML configuration read into typed structs through a declared schema.
//
// Each options struct declares its keys once, in a static Describe function:
//
//   struct GridOptions {
//     int subset_radius = 10;  // px
//     double step = 5.0;       // px
//     static void Describe(core::Schema<GridOptions>& s) {
//       s.Field("subset_radius", &GridOptions::subset_radius, "half width of a subset")
//           .Unit("px").Min(1);
//       s.Field("step", &GridOptions::step, "distance between points").Unit("px").Above(0);
//     }
//   };
//
// The declaration gives the reader (required and optional keys, defaults from the in-class
// initialisers, type and range checks, unknown keys rejected with the nearest valid name),
// the echo of the effective configuration into summary.json (ToJson), and the key table of
// docs/ (Markdown). Nested tables are declared with Table (a struct with its own Describe),
// arrays of tables ([[gauge]]) with TableArray. A struct may add cross-key rules in
//   void Validate(core::TableChecker& check) const;
// Every problem in a file is collected and reported at once as a core::InputError, each as
// "scene.toml:14: bond.tensile_strength = -1: must be > 0".
#pragma once

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/config_codec.hpp"
#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "core/suggest.hpp"

namespace rocklab::core {

// ---------------------------------------------------------------------------------------------
// The schema.

template <class T>
class Schema;

template <class T>
concept Described = requires(Schema<T>& s) {
  T::Describe(s);
};

// The schema of T, built once from T::Describe.
template <Described T>
const Schema<T>& SchemaOf();

// Given to a struct's Validate: reports cross-key problems at the key's line.
class TableChecker {
 public:
  TableChecker(const ConfigDocument& doc, const toml::table& table, std::string prefix,
               ErrorList& errors)
      : doc_(doc), table_(table), prefix_(std::move(prefix)), errors_(errors) {}
  // A problem with `key` of this table (located at the key when it is present).
  void Fail(std::string_view key, std::string what, std::string expected = {});
  const ConfigDocument& doc() const { return doc_; }
  // "bars.density" for key "density" in [bars].
  std::string Dotted(std::string_view key) const;

 private:
  const ConfigDocument& doc_;
  const toml::table& table_;
  std::string prefix_;
  ErrorList& errors_;
};

// Everything Parse needs while walking a document.
struct ParseState {
  const ConfigDocument& doc;
  ErrorList& errors;
};

std::string DottedKey(std::string_view prefix, std::string_view key);
std::string TableLabel(std::string_view prefix);  // "[grid]", or "the top level"

// Base of every declared key of T.
template <class T>
class FieldBase {
 public:
  FieldBase(std::string name, std::string doc) : name_(std::move(name)), doc_(std::move(doc)) {}
  virtual ~FieldBase() = default;
  const std::string& name() const { return name_; }
  const std::string& doc() const { return doc_; }
  bool required() const { return required_; }
  virtual bool is_table() const { return false; }
  // Decodes `node` (nullptr when the key is absent) into `obj`.
  virtual void Parse(const toml::node* node, const toml::table& parent, std::string_view prefix,
                     T& obj, ParseState& state) const = 0;
  virtual nlohmann::json Encode(const T& obj) const = 0;
  // Adds this key to `out` when a written config needs it: required, or not at its default
  // (the value in `defaults`). Tables recurse; null (an unset optional) is never written.
  virtual void Written(const T& obj, const T& defaults, nlohmann::ordered_json& out) const {
    nlohmann::json v = Encode(obj);
    if (!v.is_null() && (required_ || v != Encode(defaults))) out[name_] = v;
  }
  // Rows of the docs key table.
  virtual void Document(std::string_view prefix, std::string& out) const = 0;

 protected:
  std::string name_;
  std::string doc_;
  bool required_ = false;
};

// A scalar or array key.
template <class T, Codec V>
class ValueField : public FieldBase<T> {
 public:
  ValueField(std::string name, V T::*member, std::string doc)
      : FieldBase<T>(std::move(name), std::move(doc)), member_(member) {}

  ValueField& Required() {
    this->required_ = true;
    return *this;
  }
  ValueField& Unit(std::string unit) {
    unit_ = std::move(unit);
    return *this;
  }
  // A rule with its description for messages and docs ("must be > 0").
  ValueField& Check(std::function<bool(const V&)> ok, std::string rule) {
    checks_.push_back({std::move(ok), std::move(rule)});
    return *this;
  }
  ValueField& Min(double bound) requires internal::NumericValue<V> {
    return NumberRule([bound](double x) { return x >= bound; },
                      ">= " + internal::FormatNumber(bound));
  }
  ValueField& Max(double bound) requires internal::NumericValue<V> {
    return NumberRule([bound](double x) { return x <= bound; },
                      "<= " + internal::FormatNumber(bound));
  }
  ValueField& Above(double bound) requires internal::NumericValue<V> {
    return NumberRule([bound](double x) { return x > bound; },
                      "> " + internal::FormatNumber(bound));
  }
  ValueField& Below(double bound) requires internal::NumericValue<V> {
    return NumberRule([bound](double x) { return x < bound; },
                      "< " + internal::FormatNumber(bound));
  }
  ValueField& OneOf(std::vector<std::string> choices) requires std::same_as<V, std::string> {
    choices_ = std::move(choices);
    return *this;
  }
  ValueField& NonEmpty() requires requires(const V& v) { v.empty(); }
  {
    return Check([](const V& v) { return !v.empty(); }, "must not be empty");
  }

  void Parse(const toml::node* node, const toml::table& parent, std::string_view prefix, T& obj,
             ParseState& state) const override {
    const std::string key = DottedKey(prefix, this->name_);
    if (node == nullptr) {
      if (this->required_) {
        Location where{state.doc.name(), static_cast<int>(parent.source().begin.line), 0, key};
        state.errors.Add(where, "missing required key '" + key + "'", "expected " + Describe());
      }
      return;
    }
    const Location where = NodeLocation(state.doc, *node, key);
    const std::string shown = key + " = " + NodeText(*node);
    V value{};
    DecodeContext context{&state.doc};
    if (auto err = ValueCodec<V>::Decode(*node, value, context)) {
      state.errors.Add(where, shown, *err + (unit_.empty() ? "" : " (" + unit_ + ")"));
      return;
    }
    if constexpr (std::same_as<V, std::string>) {
      if (!choices_.empty() &&
          std::find(choices_.begin(), choices_.end(), value) == choices_.end()) {
        state.errors.Add(where, shown, ChoicesMessage(value, choices_));
        return;
      }
    }
    bool ok = true;
    for (const auto& c : checks_) {
      if (!c.ok(value)) {
        state.errors.Add(where, shown, c.rule);
        ok = false;
      }
    }
    if (ok) obj.*member_ = std::move(value);
  }

  nlohmann::json Encode(const T& obj) const override { return ValueCodec<V>::Encode(obj.*member_); }

  void Document(std::string_view prefix, std::string& out) const override {
    std::string rules;
    for (const auto& c : checks_) rules += (rules.empty() ? "" : "; ") + c.rule;
    if (!choices_.empty()) {
      std::string list;
      for (const auto& c : choices_) list += (list.empty() ? "\"" : ", \"") + c + "\"";
      rules += (rules.empty() ? "one of " : "; one of ") + list;
    }
    std::string def = "required";
    if (!this->required_) {
      T fresh{};
      nlohmann::json v = ValueCodec<V>::Encode(fresh.*member_);
      def = v.is_null() ? "unset" : "`" + v.dump() + "`";
    }
    out += "| `" + DottedKey(prefix, this->name_) + "` | " + ValueCodec<V>::TypeName() + " | " +
           def + " | " + (unit_.empty() ? "-" : unit_) + " | " + (rules.empty() ? "-" : rules) +
           " | " + this->doc_ + " |\n";
  }

 private:
  struct Rule {
    std::function<bool(const V&)> ok;
    std::string rule;
  };
  ValueField& NumberRule(std::function<bool(double)> pred, const std::string& bound) {
    return Check(
        [pred](const V& v) {
          bool all = true;
          internal::ForEachNumber(v, [&](double x) { all = all && pred(x); });
          return all;
        },
        "must be " + bound);
  }
  std::string Describe() const {
    std::string out = ValueCodec<V>::TypeName();
    if (!unit_.empty()) out += " in " + unit_;
    if (!this->doc_.empty()) out += " (" + this->doc_ + ")";
    return out;
  }

  V T::*member_;
  std::string unit_;
  std::vector<Rule> checks_;
  std::vector<std::string> choices_;
};

template <class T>
class Schema {
 public:
  template <Codec V>
  ValueField<T, V>& Field(std::string name, V T::*member, std::string doc) {
    auto field = std::make_unique<ValueField<T, V>>(std::move(name), member, std::move(doc));
    ValueField<T, V>& ref = *field;
    fields_.push_back(std::move(field));
    return ref;
  }
  // A key held by a base of T (a struct that extends another's keys with its own).
  template <Codec V, class B>
  requires(std::derived_from<T, B> && !std::same_as<T, B>) ValueField<T, V>
  &Field(std::string name, V B::*member, std::string doc) {
    return Field(std::move(name), static_cast<V T::*>(member), std::move(doc));
  }

  // A nested table [name] with its own schema. A plain member: an absent table is read as an
  // empty one (its required keys are reported missing). A std::optional member: an absent
  // table leaves it unset.
  template <class S>
  void Table(std::string name, S T::*member, std::string doc, bool required = false);
  template <class S, class B>
  requires(std::derived_from<T, B> && !std::same_as<T, B>) void Table(std::string name,
                                                                      S B::*member, std::string doc,
                                                                      bool required = false) {
    Table(std::move(name), static_cast<S T::*>(member), std::move(doc), required);
  }

  // An array of tables [[name]], each element read by S's schema.
  template <Described S>
  void TableArray(std::string name, std::vector<S> T::*member, std::string doc);

  // Reads `table` into `obj`, reporting every problem into state.errors.
  void Parse(const toml::table& table, std::string_view prefix, T& obj, ParseState& state) const;
  // The effective values of `obj` (defaults included) as JSON, for the summary echo.
  nlohmann::json ToJson(const T& obj) const;
  // The keys a config file of `obj` needs (required ones and those off their defaults), as JSON
  // in the schema's order.
  nlohmann::ordered_json WrittenJson(const T& obj, const T& defaults) const;
  // The docs key table: one row per key, nested tables flattened with dotted names.
  std::string Markdown(std::string_view prefix = {}) const;
  void DocumentRows(std::string_view prefix, std::string& out) const;

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& f : fields_) out.push_back(f->name());
    return out;
  }
  const FieldBase<T>* Find(std::string_view name) const {
    for (const auto& f : fields_) {
      if (f->name() == name) return f.get();
    }
    return nullptr;
  }

 private:
  std::vector<std::unique_ptr<FieldBase<T>>> fields_;
};

template <class T>
concept Validated = requires(const T& t, TableChecker& c) {
  t.Validate(c);
};

template <class T>
void Schema<T>::Parse(const toml::table& table, std::string_view prefix, T& obj,
                      ParseState& state) const {
  const std::size_t errors_before = state.errors.size();
  for (const auto& field : fields_) {
    field->Parse(table.get(field->name()), table, prefix, obj, state);
  }
  const std::vector<std::string> valid = names();
  for (const auto& [key, node] : table) {
    const std::string_view k = key.str();
    if (Find(k) != nullptr) continue;
    const bool is_table = node.is_table() || node.is_array_of_tables();
    const bool array_of_tables = node.is_array_of_tables();
    std::string what = is_table ? "unknown table " + std::string(array_of_tables ? "[[" : "[") +
                                      DottedKey(prefix, k) + (array_of_tables ? "]]" : "]")
                                : "unknown key '" + std::string(k) + "' in " + TableLabel(prefix);
    if (auto near = ClosestName(k, valid)) {
      what += is_table ? "; did you mean [" + DottedKey(prefix, *near) + "]?"
                       : "; did you mean '" + *near + "'?";
    } else if (!valid.empty()) {
      what += "; valid keys: " + QuotedList(valid);
    }
    Location where{state.doc.name(), static_cast<int>(key.source().begin.line), 0,
                   DottedKey(prefix, k)};
    if (where.line == 0) where.line = static_cast<int>(node.source().begin.line);
    state.errors.Add(where, what);
  }
  if constexpr (Validated<T>) {
    // Cross-key rules once this table's own keys parsed cleanly (other tables' errors aside).
    if (state.errors.size() == errors_before) {
      TableChecker checker(state.doc, table, std::string(prefix), state.errors);
      obj.Validate(checker);
    }
  }
}

template <class T>
nlohmann::json Schema<T>::ToJson(const T& obj) const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& field : fields_) out[field->name()] = field->Encode(obj);
  return out;
}

template <class T>
nlohmann::ordered_json Schema<T>::WrittenJson(const T& obj, const T& defaults) const {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& field : fields_) field->Written(obj, defaults, out);
  return out;
}

template <class T>
std::string Schema<T>::Markdown(std::string_view prefix) const {
  std::string out =
      "| key | type | default | unit | allowed | meaning |\n"
      "|---|---|---|---|---|---|\n";
  DocumentRows(prefix, out);
  return out;
}

template <class T>
void Schema<T>::DocumentRows(std::string_view prefix, std::string& out) const {
  for (const auto& field : fields_) field->Document(prefix, out);
}

namespace internal {
template <class S>
struct OptionalOf : std::false_type {};
template <class S>
struct OptionalOf<std::optional<S>> : std::true_type {
  using type = S;
};
}  // namespace internal

// [name] read into a member of type S or std::optional<S>.
template <class T, class M>
class TableField : public FieldBase<T> {
  static constexpr bool kOptional = internal::OptionalOf<M>::value;
  using S = std::conditional_t<kOptional, typename internal::OptionalOf<M>::type, M>;

 public:
  TableField(std::string name, M T::*member, std::string doc, bool required)
      : FieldBase<T>(std::move(name), std::move(doc)), member_(member) {
    this->required_ = required;
  }
  bool is_table() const override { return true; }

  void Parse(const toml::node* node, const toml::table& parent, std::string_view prefix, T& obj,
             ParseState& state) const override {
    const std::string key = DottedKey(prefix, this->name_);
    if (node == nullptr) {
      if (this->required_) {
        Location where{state.doc.name(), static_cast<int>(parent.source().begin.line), 0, key};
        state.errors.Add(where, "missing required table [" + key + "]",
                         this->doc_.empty() ? "" : "expected " + this->doc_);
        return;
      }
      if constexpr (!kOptional) {
        static const toml::table kEmpty;
        SchemaOf<S>().Parse(kEmpty, key, obj.*member_, state);
      }
      return;
    }
    const toml::table* table = node->as_table();
    if (table == nullptr) {
      state.errors.Add(NodeLocation(state.doc, *node, key), key + " = " + NodeText(*node),
                       "expected a table [" + key + "]");
      return;
    }
    if constexpr (kOptional) {
      S value{};
      SchemaOf<S>().Parse(*table, key, value, state);
      obj.*member_ = std::move(value);
    } else {
      SchemaOf<S>().Parse(*table, key, obj.*member_, state);
    }
  }

  nlohmann::json Encode(const T& obj) const override {
    if constexpr (kOptional) {
      const auto& v = obj.*member_;
      return v ? SchemaOf<S>().ToJson(*v) : nlohmann::json(nullptr);
    } else {
      return SchemaOf<S>().ToJson(obj.*member_);
    }
  }

  // A set optional table is written even when empty (its presence is the choice).
  void Written(const T& obj, const T& defaults, nlohmann::ordered_json& out) const override {
    if constexpr (kOptional) {
      if (obj.*member_) out[this->name_] = SchemaOf<S>().WrittenJson(*(obj.*member_), S{});
    } else {
      nlohmann::ordered_json sub = SchemaOf<S>().WrittenJson(obj.*member_, defaults.*member_);
      if (!sub.empty() || this->required_) out[this->name_] = std::move(sub);
    }
  }

  void Document(std::string_view prefix, std::string& out) const override {
    const std::string key = DottedKey(prefix, this->name_);
    out += "| `[" + key + "]` | table | " +
           std::string(this->required_ ? "required" : (kOptional ? "optional" : "defaults")) +
           " | - | - | " + this->doc_ + " |\n";
    SchemaOf<S>().DocumentRows(key, out);
  }

 private:
  M T::*member_;
};

// [[name]] read into std::vector<S>.
template <class T, class S>
class TableArrayField : public FieldBase<T> {
 public:
  TableArrayField(std::string name, std::vector<S> T::*member, std::string doc)
      : FieldBase<T>(std::move(name), std::move(doc)), member_(member) {}
  bool is_table() const override { return true; }

  void Parse(const toml::node* node, const toml::table&, std::string_view prefix, T& obj,
             ParseState& state) const override {
    if (node == nullptr) return;
    const std::string key = DottedKey(prefix, this->name_);
    const toml::array* array = node->as_array();
    if (array == nullptr || !array->is_array_of_tables()) {
      state.errors.Add(NodeLocation(state.doc, *node, key), key + " = " + NodeText(*node),
                       "expected an array of tables [[" + key + "]]");
      return;
    }
    std::vector<S> values(array->size());
    for (std::size_t i = 0; i < array->size(); ++i) {
      SchemaOf<S>().Parse(*array->get(i)->as_table(), key + "[" + std::to_string(i) + "]",
                          values[i], state);
    }
    obj.*member_ = std::move(values);
  }

  nlohmann::json Encode(const T& obj) const override {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : obj.*member_) out.push_back(SchemaOf<S>().ToJson(v));
    return out;
  }

  void Written(const T& obj, const T&, nlohmann::ordered_json& out) const override {
    if ((obj.*member_).empty()) return;
    nlohmann::ordered_json array = nlohmann::ordered_json::array();
    for (const auto& v : obj.*member_) array.push_back(SchemaOf<S>().WrittenJson(v, S{}));
    out[this->name_] = std::move(array);
  }

  void Document(std::string_view prefix, std::string& out) const override {
    const std::string key = DottedKey(prefix, this->name_);
    out += "| `[[" + key + "]]` | array of tables | none | - | - | " + this->doc_ + " |\n";
    SchemaOf<S>().DocumentRows(key + "[]", out);
  }

 private:
  std::vector<S> T::*member_;
};

template <class T>
template <class S>
void Schema<T>::Table(std::string name, S T::*member, std::string doc, bool required) {
  fields_.push_back(
      std::make_unique<TableField<T, S>>(std::move(name), member, std::move(doc), required));
}

template <class T>
template <Described S>
void Schema<T>::TableArray(std::string name, std::vector<S> T::*member, std::string doc) {
  fields_.push_back(
      std::make_unique<TableArrayField<T, S>>(std::move(name), member, std::move(doc)));
}

template <Described T>
const Schema<T>& SchemaOf() {
  static const Schema<T> schema = [] {
    Schema<T> s;
    T::Describe(s);
    return s;
  }();
  return schema;
}

// Reads a whole document into T; every problem is collected and thrown as one InputError.
template <Described T>
T ParseConfig(const ConfigDocument& doc) {
  ErrorList errors;
  ParseState state{doc, errors};
  T value{};
  SchemaOf<T>().Parse(doc.root(), "", value, state);
  if (!errors.empty()) {
    // Reported in file order, as a user reads the file.
    std::vector<Error> sorted = errors.errors();
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const Error& a, const Error& b) { return a.where.line < b.where.line; });
    throw InputError(std::move(sorted));
  }
  return value;
}

template <Described T>
T LoadConfig(const std::filesystem::path& path) {
  return ParseConfig<T>(ConfigDocument::Load(path));
}

// TOML text of a JSON object: objects become tables, arrays of objects arrays of tables, nulls
// are left out.
std::string JsonToToml(const nlohmann::ordered_json& object, std::string_view header = {});

// Copies each dotted key of `shown` ("roi.shape") from `all` into `written` (a table's new key
// goes last).
void ShowKeys(nlohmann::ordered_json& written, const nlohmann::json& all,
              const std::vector<std::string_view>& shown);

// The config file of `obj` as the schema that reads it defines it: the required keys and those
// off their defaults, so that a module hands another a typed config, and a generator writes the
// file a user would, with no key spelled twice. Paths are written as held (relative ones stay
// relative to the file's folder). `header` is a leading comment; the dotted keys of `shown` are
// written even at their defaults, so that the file shows the choice a reader may change.
template <Described T>
std::string ConfigToToml(const T& obj, std::string_view header = {},
                         const std::vector<std::string_view>& shown = {}) {
  nlohmann::ordered_json written = SchemaOf<T>().WrittenJson(obj, T{});
  ShowKeys(written, SchemaOf<T>().ToJson(obj), shown);
  return JsonToToml(written, header);
}

// The line of `key` (dotted: "contact.stiffness_ratio") in `table`; 0 when it is not there.
int LineOf(const toml::table& table, std::string_view key);

// `e` with each problem that names no file put in `config`, at the line of its key there (a
// library that checks a typed config does not know the file it came from).
InputError LocatedIn(const InputError& e, const std::filesystem::path& config);

// The effective configuration for the summary echo.
template <Described T>
nlohmann::json ConfigToJson(const T& value) {
  return SchemaOf<T>().ToJson(value);
}

}  // namespace rocklab::core
