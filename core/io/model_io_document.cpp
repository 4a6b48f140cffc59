// From model text to a JSON document: syntax errors with line and column, duplicate keys,
// number literals too large for a double.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "io/model_io_tables.h"

namespace flexmbd::io::detail {

namespace {

// Text with each overflowing number literal replaced by a marked string, and where.
struct MarkedText {
  struct Replacement {
    std::size_t at, marked_size, original_at, original_size;
  };
  std::string text;
  std::vector<Replacement> replacements;

  // Position in the original text of position `p` of `text`.
  std::size_t original(std::size_t p) const {
    std::size_t shift = 0;  // marked text longer than the original so far
    for (const auto& r : replacements) {
      if (p < r.at) break;
      if (p < r.at + r.marked_size) return r.original_at;
      shift += r.marked_size - r.original_size;
    }
    return p - shift;
  }
};

bool numberChar(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

// Replaces number literals that overflow a double (1e999) by "\u0000overflow:1e999" strings:
// the JSON parser would stop at them, and the reader reports them at their paths.
MarkedText markOverflows(const std::string& text) {
  MarkedText out;
  out.text.reserve(text.size());
  bool in_string = false;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    // Strings are copied as they are, escapes included.
    if (in_string || c == '"') {
      out.text += c;
      if (in_string && c == '\\' && i + 1 < text.size())
        out.text += text[++i];
      else if (c == '"')
        in_string = !in_string;
      ++i;
      continue;
    }
    if (!(c == '-' || (c >= '0' && c <= '9'))) {
      out.text += text[i++];
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && numberChar(text[end])) ++end;
    const std::string literal = text.substr(i, end - i);
    char* parsed_end = nullptr;
    const double value = std::strtod(literal.c_str(), &parsed_end);
    if (std::isinf(value) && parsed_end == literal.c_str() + literal.size()) {
      const std::string marked = "\"\\u0000" + kOverflowMark.substr(1) + literal + "\"";
      out.replacements.push_back({out.text.size(), marked.size(), i, literal.size()});
      out.text += marked;
    } else {
      out.text += literal;
    }
    i = end;
  }
  return out;
}

// Records the path of each key that repeats one of the same object, while the parser runs.
class DuplicateKeys {
 public:
  bool operator()(int, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        elementStarts();
        stack_.push_back({event == E::object_start, {}, "", 0});
        break;
      case E::object_end:
      case E::array_end:
        if (!stack_.empty()) stack_.pop_back();
        break;
      case E::key:
        if (!stack_.empty()) {
          Frame& frame = stack_.back();
          frame.key = parsed.get<std::string>();
          if (!frame.keys.insert(frame.key).second) found_.push_back(currentPath());
        }
        break;
      case E::value:
        elementStarts();
        break;
    }
    return true;
  }

  const std::vector<std::vector<PathStep>>& found() const { return found_; }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;    // objects: the key being read
    std::size_t count;  // arrays: elements started
  };

  void elementStarts() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().count;
  }

  std::vector<PathStep> currentPath() const {
    std::vector<PathStep> steps;
    for (const auto& frame : stack_) {
      if (frame.object)
        steps.emplace_back(frame.key);
      else
        steps.emplace_back(frame.count - 1);
    }
    return steps;
  }

  std::vector<Frame> stack_;
  std::vector<std::vector<PathStep>> found_;
};

// "invalid JSON at line L, column C: <the parser's reason>", from a 0-based position.
std::string syntaxMessage(const std::string& text, std::size_t position, const std::string& what) {
  position = std::min(position, text.size());
  const auto begin = text.begin();
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(
                                   begin, begin + static_cast<std::ptrdiff_t>(position), '\n'));
  const std::size_t line_start = position == 0 ? 0 : text.rfind('\n', position - 1);
  const std::size_t column =
      line_start == std::string::npos || position == 0 ? position + 1 : position - line_start;
  // The parser's own text starts "[json.exception...] parse error at line 1, column 2: ".
  std::string reason = what;
  const std::size_t head = what.find("parse error");
  const std::size_t colon = head == std::string::npos ? head : what.find(": ", head);
  if (colon != std::string::npos) reason = what.substr(colon + 2);
  return "invalid JSON at line " + std::to_string(line) + ", column " + std::to_string(column) +
         ": " + reason;
}

// Deepest nesting of objects and arrays accepted (models, modes files and plans need fewer
// than ten); deeper documents are refused before they are parsed.
constexpr int kMaxDepth = 64;

// The byte offset where `text` nests deeper than kMaxDepth (strings skipped), or npos.
std::size_t tooDeep(const std::string& text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxDepth) return i;
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return std::string::npos;
}

}  // namespace

bool parseDocument(const std::string& text, Json& doc, Issues& issues) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    issues.push_back({"", "empty model file"});
    return false;
  }
  if (const std::size_t at = tooDeep(text); at != std::string::npos) {
    issues.push_back({"", "nested deeper than " + std::to_string(kMaxDepth) +
                              " objects and arrays (at byte " + std::to_string(at) + ")"});
    return false;
  }
  const MarkedText marked = markOverflows(text);
  DuplicateKeys duplicates;
  try {
    doc = Json::parse(marked.text, std::ref(duplicates));
  } catch (const Json::parse_error& e) {
    const std::size_t position = e.byte > 0 ? marked.original(e.byte - 1) : 0;
    issues.push_back({"", syntaxMessage(text, position, e.what())});
    return false;
  } catch (const Json::exception& e) {
    issues.push_back({"", std::string("invalid JSON: ") + e.what()});
    return false;
  }
  for (const auto& steps : duplicates.found()) {
    issues.push_back({renderPath(doc, steps), "duplicate key (only one may be given)"});
  }
  return true;
}

std::string renderPath(const Json& doc, const std::vector<PathStep>& steps) {
  static const std::set<std::string> named_lists{"bodies", "joints", "forces", "sensors"};
  std::string path;
  const Json* node = &doc;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (const auto* key = std::get_if<std::string>(&steps[i])) {
      path = joinPath(path, *key);
      node = node && node->is_object() && node->contains(*key) ? &(*node)[*key] : nullptr;
      continue;
    }
    const std::size_t index = std::get<std::size_t>(steps[i]);
    const bool listed =
        i == 1 && named_lists.count(path) && node && node->is_array() && index < node->size();
    path = listed ? itemPaths(*node, path)[index] : indexPath(path, index);
    node = node && node->is_array() && index < node->size() ? &(*node)[index] : nullptr;
  }
  return path;
}

}  // namespace flexmbd::io::detail
