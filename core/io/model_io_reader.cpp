#include "io/model_io_reader.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <set>

#include "math/expression.h"

namespace flexmbd::io::detail {

// Ranges.

bool Limits::contains(double v) const {
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Limits::describe() const {
  if (!text.empty()) return text;
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string("in ") + (lo_open ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) +
           (hi_open ? ")" : "]");
  }
  if (has_lo) return (lo_open ? "> " : ">= ") + formatNumber(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + formatNumber(hi);
  return "";
}

Limits anyNumber() { return Limits{}; }
Limits positive() { return Limits{0.0, Limits{}.hi, true, false, ""}; }
Limits nonNegative() { return atLeast(0.0); }
Limits atLeast(double lo) { return Limits{lo, Limits{}.hi, false, false, ""}; }
Limits fraction() { return Limits{0.0, 1.0, false, false, ""}; }

// Paths.

std::string joinPath(const std::string& base, const std::string& key) {
  if (base.empty()) return key;
  if (key.empty()) return base;
  return base + "." + key;
}

std::string indexPath(const std::string& base, std::size_t index) {
  return base + "[" + std::to_string(index) + "]";
}

const std::string kOverflowMark("\0overflow:", 10);

bool isOverflow(const Json& v) {
  return v.is_string() &&
         v.get_ref<const std::string&>().compare(0, kOverflowMark.size(), kOverflowMark) == 0;
}

bool hasIssueAt(const Issues& issues, const std::string& path) {
  return std::any_of(issues.begin(), issues.end(), [&path](const spec::Issue& issue) {
    const std::string& p = issue.path;
    return p.compare(0, path.size(), path) == 0 &&
           (p.size() == path.size() || p[path.size()] == '.' || p[path.size()] == '[');
  });
}

namespace {

void addIssue(Issues& issues, const std::string& path, const std::string& message) {
  issues.push_back({path, message});
}

std::string sizesText(const std::vector<std::size_t>& sizes) {
  std::string text;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (i) text += i + 1 == sizes.size() ? " or " : ", ";
    text += std::to_string(sizes[i]);
  }
  return text;
}

}  // namespace

std::string oneOf(const std::vector<std::string>& choices) {
  std::string text = "one of ";
  for (std::size_t i = 0; i < choices.size(); ++i) text += (i ? ", " : "") + choices[i];
  return text;
}

// Values.

std::optional<double> readNumber(const Json& v, const std::string& path, const Limits& limits,
                                 Issues& issues) {
  if (isOverflow(v)) {
    addIssue(issues, path, "must be finite");
    return std::nullopt;
  }
  if (!v.is_number()) {
    addIssue(issues, path, "must be a number");
    return std::nullopt;
  }
  const double value = v.get<double>();
  if (!limits.contains(value)) {
    addIssue(issues, path, "must be " + limits.describe());
    return std::nullopt;
  }
  return value;
}

std::optional<int> readInteger(const Json& v, const std::string& path, const Limits& limits,
                               Issues& issues) {
  // Integers as written (8) or as integral floats (8.0), within the range of int.
  if (isOverflow(v)) {
    addIssue(issues, path, "must be finite");
    return std::nullopt;
  }
  bool integral = v.is_number_integer();
  if (v.is_number_float()) {
    const double d = v.get<double>();
    integral = d == std::floor(d);
  }
  if (!integral) {
    addIssue(issues, path, "must be an integer");
    return std::nullopt;
  }
  const double value = v.get<double>();
  if (value < INT_MIN || value > INT_MAX) {
    addIssue(issues, path, "is out of range");
    return std::nullopt;
  }
  if (!limits.contains(value)) {
    addIssue(issues, path, "must be " + limits.describe());
    return std::nullopt;
  }
  return static_cast<int>(value);
}

std::optional<std::vector<double>> readNumbers(const Json& v, const std::string& path,
                                               const std::vector<std::size_t>& sizes,
                                               const Limits& limits, Issues& issues) {
  const bool size_ok =
      v.is_array() && std::find(sizes.begin(), sizes.end(), v.size()) != sizes.end();
  const bool numbers_ok = v.is_array() && std::all_of(v.begin(), v.end(), [](const Json& e) {
                            return e.is_number() || isOverflow(e);
                          });
  if (!size_ok || !numbers_ok) {
    addIssue(issues, path, "must be an array of " + sizesText(sizes) + " numbers");
    return std::nullopt;
  }
  // Each element checked at its own path ("gravity[2]: must be finite").
  std::vector<double> values;
  bool ok = true;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto value = readNumber(v[i], indexPath(path, i), limits, issues);
    ok = ok && value.has_value();
    values.push_back(value.value_or(0.0));
  }
  if (!ok) return std::nullopt;
  return values;
}

std::optional<spec::Vec3> readVec3(const Json& v, const std::string& path, bool nonzero,
                                   Issues& issues) {
  const auto values = readNumbers(v, path, {3}, anyNumber(), issues);
  if (!values) return std::nullopt;
  const spec::Vec3 result{(*values)[0], (*values)[1], (*values)[2]};
  if (nonzero && result[0] == 0.0 && result[1] == 0.0 && result[2] == 0.0) {
    addIssue(issues, path, "must be nonzero");
    return std::nullopt;
  }
  return result;
}

std::optional<spec::Expr> readExpression(const Json& v, const std::string& path, Issues& issues) {
  if (v.is_number() || isOverflow(v)) {
    const auto value = readNumber(v, path, anyNumber(), issues);
    if (!value) return std::nullopt;
    return spec::Expr{formatNumber(*value)};
  }
  if (!v.is_string()) {
    addIssue(issues, path, "must be a number or a string expression of t");
    return std::nullopt;
  }
  const std::string& text = v.get_ref<const std::string&>();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    addIssue(issues, path, "must not be empty");
    return std::nullopt;
  }
  if (text.size() > kMaxExpressionLength) {
    addIssue(issues, path, "an expression of " + std::to_string(text.size()) +
                               " characters; at most " + std::to_string(kMaxExpressionLength) +
                               " are accepted");
    return std::nullopt;
  }
  const std::string problem = Expression::check(text);
  if (!problem.empty()) {
    addIssue(issues, path, "invalid expression of t: " + problem);
    return std::nullopt;
  }
  return spec::Expr{text};
}

std::optional<std::string> readChoice(const Json& v, const std::string& path,
                                      const std::vector<std::string>& choices,
                                      const std::map<std::string, std::string>& aliases,
                                      Issues& issues) {
  if (!v.is_string() || isOverflow(v)) {
    addIssue(issues, path, "must be a string, " + oneOf(choices));
    return std::nullopt;
  }
  const std::string& value = v.get_ref<const std::string&>();
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return value;
  const auto alias = aliases.find(value);
  if (alias != aliases.end()) return alias->second;
  addIssue(issues, path, "must be " + oneOf(choices) + " (not '" + value + "')");
  return std::nullopt;
}

// Object reader.

ObjectReader::ObjectReader(const Json& j, std::string path, Issues& issues)
    : path_(std::move(path)), issues_(&issues) {
  if (j.is_object()) {
    object_ = &j;
  } else {
    addIssue(issues, path_, "must be an object");
  }
}

void ObjectReader::error(const std::string& key, const std::string& message) const {
  addIssue(*issues_, pathOf(key), message);
}

bool ObjectReader::has(const std::string& key) const { return object_ && object_->contains(key); }

bool ObjectReader::failed(const std::string& key) const {
  return hasIssueAt(*issues_, pathOf(key));
}

const Json* ObjectReader::take(const std::string& key, Need need) {
  if (!object_) return nullptr;
  const auto it = object_->find(key);
  if (it == object_->end()) {
    if (need == kRequired) error(key, "is required");
    return nullptr;
  }
  if (std::find(taken_.begin(), taken_.end(), key) == taken_.end()) taken_.push_back(key);
  return &*it;
}

std::optional<double> ObjectReader::number(const std::string& key, const Limits& limits,
                                           Need need) {
  const Json* v = take(key, need);
  return v ? readNumber(*v, pathOf(key), limits, *issues_) : std::nullopt;
}

std::optional<int> ObjectReader::integer(const std::string& key, const Limits& limits, Need need) {
  const Json* v = take(key, need);
  return v ? readInteger(*v, pathOf(key), limits, *issues_) : std::nullopt;
}

std::optional<bool> ObjectReader::boolean(const std::string& key, Need need) {
  const Json* v = take(key, need);
  if (!v) return std::nullopt;
  if (!v->is_boolean()) {
    error(key, "must be true or false");
    return std::nullopt;
  }
  return v->get<bool>();
}

std::optional<std::string> ObjectReader::string(const std::string& key, Need need,
                                                bool allow_empty) {
  const Json* v = take(key, need);
  if (!v) return std::nullopt;
  if (!v->is_string() || isOverflow(*v)) {
    error(key, "must be a string");
    return std::nullopt;
  }
  if (!allow_empty && v->get_ref<const std::string&>().empty()) {
    error(key, "must not be empty");
    return std::nullopt;
  }
  return v->get<std::string>();
}

std::optional<std::string> ObjectReader::choice(const std::string& key,
                                                const std::vector<std::string>& choices, Need need,
                                                const std::map<std::string, std::string>& aliases) {
  const Json* v = take(key, need);
  return v ? readChoice(*v, pathOf(key), choices, aliases, *issues_) : std::nullopt;
}

std::optional<spec::Vec3> ObjectReader::vec3(const std::string& key, Need need, bool nonzero) {
  const Json* v = take(key, need);
  return v ? readVec3(*v, pathOf(key), nonzero, *issues_) : std::nullopt;
}

std::optional<std::vector<double>> ObjectReader::numbers(const std::string& key,
                                                         const std::vector<std::size_t>& sizes,
                                                         const Limits& limits, Need need) {
  const Json* v = take(key, need);
  return v ? readNumbers(*v, pathOf(key), sizes, limits, *issues_) : std::nullopt;
}

std::optional<std::array<int, 2>> ObjectReader::intPair(const std::string& key,
                                                        const Limits& limits, Need need) {
  const Json* v = take(key, need);
  if (!v) return std::nullopt;
  if (!v->is_array() || v->size() != 2) {
    error(key, "must be an array of 2 integers");
    return std::nullopt;
  }
  const auto a = readInteger((*v)[0], indexPath(pathOf(key), 0), limits, *issues_);
  const auto b = readInteger((*v)[1], indexPath(pathOf(key), 1), limits, *issues_);
  if (!a || !b) return std::nullopt;
  return std::array<int, 2>{*a, *b};
}

std::optional<spec::Expr> ObjectReader::expression(const std::string& key, Need need) {
  const Json* v = take(key, need);
  return v ? readExpression(*v, pathOf(key), *issues_) : std::nullopt;
}

void ObjectReader::finish(const std::function<std::string(const std::string&)>& hint) {
  if (!object_) return;
  for (const auto& item : object_->items()) {
    const std::string& key = item.key();
    if (std::find(taken_.begin(), taken_.end(), key) != taken_.end()) continue;
    const std::string message = hint ? hint(key) : std::string();
    error(key, message.empty() ? "unknown key" : message);
  }
}

// Names and kinds.

std::string nameProblem(const Json& v) {
  if (!v.is_string() || isOverflow(v)) return "must be a string";
  const std::string& name = v.get_ref<const std::string&>();
  if (name.empty()) return "must not be empty";
  for (char c : name) {
    if (c == '.' || c == ',' || c == '[' || c == ']' || c == '"' ||
        static_cast<unsigned char>(c) < 0x20) {
      return "must not contain '.', ',', '[', ']', '\"' or control characters";
    }
  }
  return "";
}

std::vector<std::string> itemPaths(const Json& list, const std::string& base) {
  std::vector<std::string> paths;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Json& item = list[i];
    const auto name = item.is_object() ? item.find("name") : item.end();
    const bool usable = item.is_object() && name != item.end() && nameProblem(*name).empty() &&
                        seen.insert(name->get<std::string>()).second;
    paths.push_back(usable ? joinPath(base, name->get<std::string>()) : indexPath(base, i));
  }
  return paths;
}

void checkUniqueNames(const Json& list, const std::vector<std::string>& paths,
                      const std::string& noun, Issues& issues) {
  std::map<std::string, std::string> first;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Json& item = list[i];
    if (!item.is_object() || !item.contains("name") || !nameProblem(item["name"]).empty()) continue;
    const std::string name = item["name"].get<std::string>();
    const auto [it, inserted] = first.emplace(name, paths[i]);
    if (!inserted) {
      addIssue(issues, joinPath(paths[i], "name"),
               "duplicate " + noun + " name '" + name + "' (also " + it->second + ")");
    }
  }
}

int selectKind(ObjectReader& r, const std::string& key, const std::vector<std::string>& names,
               const std::string& implicit_kind, const std::string& implicit_when) {
  std::vector<std::string> choices = names;
  if (!r.has(key) && !implicit_kind.empty() && r.has(implicit_when)) {
    choices = {implicit_kind};
  } else {
    const Json* v = r.take(key, kOptional);
    if (!v) {
      std::string message = "is required (" + oneOf(names) + ")";
      if (!implicit_kind.empty()) message += "; or give " + implicit_when + " for " + implicit_kind;
      r.error(key, message);
      return -1;
    }
    const auto value = readChoice(*v, r.pathOf(key), names, {}, r.issues());
    if (!value) return -1;
    choices = {*value};
  }
  const auto it = std::find(names.begin(), names.end(), choices.front());
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::string notUsedBy(const std::string& noun, const std::string& kind,
                      const std::vector<std::string>& users) {
  const bool vowel = !kind.empty() && std::string("aeiou").find(kind[0]) != std::string::npos;
  std::string text =
      std::string("not used by ") + (vowel ? "an " : "a ") + kind + " " + noun + " (only by ";
  for (std::size_t i = 0; i < users.size(); ++i) text += (i ? ", " : "") + users[i];
  return text + ")";
}

}  // namespace flexmbd::io::detail
