// Internal to core/io (engine code never includes it): the table-driven JSON reader behind
// model_io.cpp. Each object type of the model format is described once, as a Table of Fields
// (key, type, constraint, default, where the value goes); reading an object applies its table
// through an ObjectReader, which records every problem with its path and reports the keys no
// field took as unknown. The same tables can describe the format (schema, docs).
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/csv.h"
#include "model/spec.h"

namespace flexmbd::io::detail {

// Ordered, so that problems are reported and overrides written in file order.
using Json = nlohmann::ordered_json;
using Issues = std::vector<spec::Issue>;

enum class Need { Optional, Required };
inline constexpr Need kOptional = Need::Optional;
inline constexpr Need kRequired = Need::Required;

// The allowed range of a number.
struct Limits {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  std::string text;  // replaces the generated range in messages ("in [-1/3, 0]")

  bool contains(double v) const;
  // "> 0", ">= 1", "in [0, 1]", "in [0, 0.5)"; "" when unbounded.
  std::string describe() const;
};
Limits anyNumber();
Limits positive();          // > 0
Limits nonNegative();       // >= 0
Limits atLeast(double lo);  // >= lo
Limits fraction();          // in [0, 1]

// "a" + "b" -> "a.b", "" + "b" -> "b", "a" + "" -> "a"; "a" + 2 -> "a[2]".
std::string joinPath(const std::string& base, const std::string& key);
std::string indexPath(const std::string& base, std::size_t index);

// The parser replaces a number literal too large for a double (1e999) by a marked string,
// so that the problem is reported at its path ("must be finite") with all the others.
extern const std::string kOverflowMark;
bool isOverflow(const Json& v);

// True when a problem was recorded at `path` or inside it ("a.s" is inside "a", "a[1]" too).
bool hasIssueAt(const Issues& issues, const std::string& path);

// Readers of one value: each records its problems at `path` and returns nothing on error.
std::optional<double> readNumber(const Json& v, const std::string& path, const Limits& limits,
                                 Issues& issues);
std::optional<int> readInteger(const Json& v, const std::string& path, const Limits& limits,
                               Issues& issues);
// An array of numbers whose length is one of `sizes`, each within `limits`.
std::optional<std::vector<double>> readNumbers(const Json& v, const std::string& path,
                                               const std::vector<std::size_t>& sizes,
                                               const Limits& limits, Issues& issues);
std::optional<spec::Vec3> readVec3(const Json& v, const std::string& path, bool nonzero,
                                   Issues& issues);
// A number (kept as its shortest exact text) or a string expression of t.
// Longest expression of t accepted (characters); longer ones are refused before muParser
// compiles them.
constexpr std::size_t kMaxExpressionLength = 1000;
std::optional<spec::Expr> readExpression(const Json& v, const std::string& path, Issues& issues);
// One of `choices`, or an alias of one (stored as the choice it stands for).
std::optional<std::string> readChoice(const Json& v, const std::string& path,
                                      const std::vector<std::string>& choices,
                                      const std::map<std::string, std::string>& aliases,
                                      Issues& issues);
// "must be one of a, b, c".
std::string oneOf(const std::vector<std::string>& choices);

// One JSON object being read: hands out its values by key, remembers which keys were taken,
// and reports the others as unknown in finish(). Problems are recorded with their paths.
class ObjectReader {
 public:
  // Records "must be an object" when `j` is not one; the reader is then not valid() and every
  // getter returns nothing.
  ObjectReader(const Json& j, std::string path, Issues& issues);

  bool valid() const { return object_ != nullptr; }
  const std::string& path() const { return path_; }
  std::string pathOf(const std::string& key) const { return joinPath(path_, key); }
  Issues& issues() const { return *issues_; }
  // Records a problem at `key` ("" = the object itself).
  void error(const std::string& key, const std::string& message) const;
  bool has(const std::string& key) const;
  // True when a problem was recorded at `key` or inside it (checks across keys skip it then).
  bool failed(const std::string& key) const;

  // The value at `key`, marked as taken; nullptr when absent ("is required" if `need` says so).
  const Json* take(const std::string& key, Need need);
  std::optional<double> number(const std::string& key, const Limits& limits, Need need);
  std::optional<int> integer(const std::string& key, const Limits& limits, Need need);
  std::optional<bool> boolean(const std::string& key, Need need);
  std::optional<std::string> string(const std::string& key, Need need, bool allow_empty);
  std::optional<std::string> choice(const std::string& key, const std::vector<std::string>& choices,
                                    Need need,
                                    const std::map<std::string, std::string>& aliases = {});
  std::optional<spec::Vec3> vec3(const std::string& key, Need need, bool nonzero);
  std::optional<std::vector<double>> numbers(const std::string& key,
                                             const std::vector<std::size_t>& sizes,
                                             const Limits& limits, Need need);
  std::optional<std::array<int, 2>> intPair(const std::string& key, const Limits& limits,
                                            Need need);
  std::optional<spec::Expr> expression(const std::string& key, Need need);

  // Reports every key present but never taken: `hint(key)` when it says something, else
  // "unknown key".
  void finish(const std::function<std::string(const std::string&)>& hint = nullptr);

 private:
  const Json* object_ = nullptr;
  std::string path_;
  Issues* issues_;
  std::vector<std::string> taken_;
};

// What a field accepts, for messages, docs and a schema.
struct FieldInfo {
  std::string key;
  std::string type;  // "number", "integer", "array of 3 numbers", "object", ...
  bool required = false;
  std::string constraint;    // "> 0", "nonzero", "one of ...", "" = none
  std::string default_text;  // for optional keys with a default; "" = none (left unset)
  std::string object;        // nested definition, for "object"/"array" types ("material")
};

template <class T>
struct Field {
  FieldInfo info;
  std::function<void(ObjectReader&, T&)> read;
};

template <class T>
using Table = std::vector<Field<T>>;

// An object whose accepted keys depend on a discriminating key ("type" of a body).
template <class T>
struct Kind {
  std::string name;                              // value of the discriminating key
  std::function<void(T&)> tag;                   // stores the kind into the spec
  Table<T> fields;                               // keys accepted besides the common ones
  std::function<void(ObjectReader&, T&)> check;  // checks across keys (may be empty)
};

template <class T>
struct Kinds {
  Kinds(std::string noun_, Table<T> common_, std::vector<Kind<T>> kinds_, std::string key_ = "type",
        std::string implicit_kind_ = "", std::string implicit_when_ = "")
      : noun(std::move(noun_)),
        common(std::move(common_)),
        kinds(std::move(kinds_)),
        key(std::move(key_)),
        implicit_kind(std::move(implicit_kind_)),
        implicit_when(std::move(implicit_when_)) {}

  std::string noun;  // "body": messages say "not used by a beam body"
  Table<T> common;   // keys of every kind (read even when the kind is unknown)
  std::vector<Kind<T>> kinds;
  std::string key;            // the discriminating key
  std::string implicit_kind;  // kind taken when `key` is absent but `implicit_when` is present
  std::string implicit_when;
};

// Names of items in bodies/joints/forces/sensors.
// "" when `v` is a usable name, else what is wrong with it.
std::string nameProblem(const Json& v);
// Path of each item of `list` (at `base`): base.NAME for a usable name not used by an earlier
// item, else base[i].
std::vector<std::string> itemPaths(const Json& list, const std::string& base);
// Reports each repeated name at its item's "name".
void checkUniqueNames(const Json& list, const std::vector<std::string>& paths,
                      const std::string& noun, Issues& issues);

// Index into `names` of the kind given at `key`, reporting a missing or unknown one; -1 then.
int selectKind(ObjectReader& r, const std::string& key, const std::vector<std::string>& names,
               const std::string& implicit_kind, const std::string& implicit_when);
// "not used by a spherical joint (only by revolute, prismatic)".
std::string notUsedBy(const std::string& noun, const std::string& kind,
                      const std::vector<std::string>& users);

// Reads `j` at `path` with `table`; false when it is not an object.
template <class T>
bool readObject(const Json& j, const std::string& path, const Table<T>& table, T& out,
                Issues& issues) {
  ObjectReader r(j, path, issues);
  if (!r.valid()) return false;
  for (const auto& field : table) field.read(r, out);
  r.finish();
  return true;
}

// Reads `j` at `path` as one of `def`'s kinds; the kind read, or nullptr when it is unknown.
template <class T>
const Kind<T>* readKind(const Json& j, const std::string& path, const Kinds<T>& def, T& out,
                        Issues& issues) {
  ObjectReader r(j, path, issues);
  if (!r.valid()) return nullptr;
  std::vector<std::string> names;
  for (const auto& kind : def.kinds) names.push_back(kind.name);
  const int index = selectKind(r, def.key, names, def.implicit_kind, def.implicit_when);
  for (const auto& field : def.common) field.read(r, out);
  if (index < 0) return nullptr;
  const Kind<T>& kind = def.kinds[static_cast<std::size_t>(index)];
  if (kind.tag) kind.tag(out);
  for (const auto& field : kind.fields) field.read(r, out);
  if (kind.check) kind.check(r, out);
  // A key of another kind is "not used by" this one rather than unknown.
  r.finish([&def, &kind](const std::string& key) {
    std::vector<std::string> users;
    for (const auto& other : def.kinds) {
      for (const auto& field : other.fields) {
        if (field.info.key == key) users.push_back(other.name);
      }
    }
    return users.empty() ? std::string() : notUsedBy(def.noun, kind.name, users);
  });
  return &kind;
}

// Default shown for an optional key: the value a default-constructed spec holds.
inline std::string defaultText(double v) { return formatNumber(v); }
inline std::string defaultText(int v) { return std::to_string(v); }
inline std::string defaultText(bool v) { return v ? "true" : "false"; }
inline std::string defaultText(const std::string& v) { return v; }
inline std::string defaultText(const spec::Expr& v) { return v.text; }
template <class V>
std::string defaultText(const std::optional<V>&) {
  return "";
}
template <class V, std::size_t N>
std::string defaultText(const std::array<V, N>& v) {
  std::string text = "[";
  for (std::size_t i = 0; i < N; ++i) text += (i ? ", " : "") + defaultText(v[i]);
  return text + "]";
}

template <class T, class M>
FieldInfo info(const std::string& key, const std::string& type, Need need,
               const std::string& constraint, M T::*member) {
  FieldInfo result{key, type, need == kRequired, constraint, "", ""};
  if (need == kOptional) result.default_text = defaultText(T{}.*member);
  return result;
}

// Field factories: one line per key in the tables.
template <class T, class M>
Field<T> number(const std::string& key, M T::*member, const Limits& limits, Need need = kOptional) {
  return {info(key, "number", need, limits.describe(), member), [=](ObjectReader& r, T& out) {
            if (auto v = r.number(key, limits, need)) out.*member = *v;
          }};
}

template <class T>
Field<T> integer(const std::string& key, int T::*member, const Limits& limits,
                 Need need = kOptional) {
  return {info(key, "integer", need, limits.describe(), member), [=](ObjectReader& r, T& out) {
            if (auto v = r.integer(key, limits, need)) out.*member = *v;
          }};
}

template <class T>
Field<T> boolean(const std::string& key, bool T::*member) {
  return {info(key, "boolean", kOptional, "", member), [=](ObjectReader& r, T& out) {
            if (auto v = r.boolean(key, kOptional)) out.*member = *v;
          }};
}

template <class T>
Field<T> text(const std::string& key, std::string T::*member, Need need = kOptional,
              bool allow_empty = true) {
  return {info(key, "string", need, allow_empty ? "" : "not empty", member),
          [=](ObjectReader& r, T& out) {
            if (auto v = r.string(key, need, allow_empty)) out.*member = *v;
          }};
}

template <class T>
Field<T> choice(const std::string& key, std::string T::*member,
                const std::vector<std::string>& choices, Need need = kOptional,
                const std::map<std::string, std::string>& aliases = {}) {
  return {info(key, "string", need, oneOf(choices), member), [=](ObjectReader& r, T& out) {
            if (auto v = r.choice(key, choices, need, aliases)) out.*member = *v;
          }};
}

template <class T, class M>
Field<T> vec3(const std::string& key, M T::*member, Need need = kOptional, bool nonzero = false) {
  return {info(key, "array of 3 numbers", need, nonzero ? "nonzero" : "", member),
          [=](ObjectReader& r, T& out) {
            if (auto v = r.vec3(key, need, nonzero)) out.*member = *v;
          }};
}

template <class T>
Field<T> intPair(const std::string& key, std::array<int, 2> T::*member, const Limits& limits) {
  return {info(key, "array of 2 integers", kOptional, "each " + limits.describe(), member),
          [=](ObjectReader& r, T& out) {
            if (auto v = r.intPair(key, limits, kOptional)) out.*member = *v;
          }};
}

template <class T>
Field<T> expression(const std::string& key, spec::Expr T::*member, Need need = kRequired) {
  return {info(key, "number or expression of t", need, "", member), [=](ObjectReader& r, T& out) {
            if (auto v = r.expression(key, need)) out.*member = *v;
          }};
}

// A nested object read with its own table (`table` returns a static table).
template <class T, class M>
Field<T> object(const std::string& key, M T::*member, const Table<M>& (*table)(),
                const std::string& definition, Need need = kOptional) {
  FieldInfo fi{key, "object", need == kRequired, "", "", definition};
  return {fi, [=](ObjectReader& r, T& out) {
            if (const Json* v = r.take(key, need))
              readObject(*v, r.pathOf(key), table(), out.*member, r.issues());
          }};
}

// The `name` of a list item (checked for uniqueness by the list).
template <class T>
Field<T> name() {
  const std::string rule = "unique in its list; not empty; no . , [ ] \" or control characters";
  FieldInfo fi{"name", "string", true, rule, "", ""};
  return {fi, [](ObjectReader& r, T& out) {
            const Json* v = r.take("name", kRequired);
            if (!v) return;
            const std::string problem = nameProblem(*v);
            if (!problem.empty()) {
              r.error("name", problem);
              return;
            }
            out.name = v->get<std::string>();
          }};
}

// A list of items of several kinds (bodies, joints, ...), each item addressed by its name.
template <class T, class M>
Field<T> list(const std::string& key, std::vector<M> T::*member, const Kinds<M>& (*kinds)(),
              const std::string& definition) {
  FieldInfo fi{key, "array", false, "", "[]", definition};
  return {fi, [=](ObjectReader& r, T& out) {
            const Json* items = r.take(key, kOptional);
            if (!items) return;
            if (!items->is_array()) {
              r.error(key, "must be an array");
              return;
            }
            const auto paths = itemPaths(*items, r.pathOf(key));
            checkUniqueNames(*items, paths, kinds().noun, r.issues());
            for (std::size_t i = 0; i < items->size(); ++i) {
              M item;
              item.path = paths[i];
              if (readKind((*items)[i], paths[i], kinds(), item, r.issues())) {
                (out.*member).push_back(std::move(item));
              }
            }
          }};
}

}  // namespace flexmbd::io::detail
