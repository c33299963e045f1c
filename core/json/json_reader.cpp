#include "core/json/json_reader.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <system_error>
#include <vector>

#include "core/base/file_loc.h"
#include "core/base/quote.h"

namespace urushi {

namespace fs = std::filesystem;

namespace {

// The line and column of byte `at` (0-based) of `text`, both counted from 1.
FileLoc place(std::string_view text, std::size_t at, const fs::path& file) {
  FileLoc where{file.string(), 1, 1};
  for (std::size_t i = 0; i < std::min(at, text.size()); ++i)
    text[i] == '\n' ? (++where.line, where.column = 1) : ++where.column;
  return where;
}

// The first '[' or '{' nested deeper than kMaxJsonDepth, outside strings; npos if none. Checked before nlohmann
// sees the text, so that no recursive code (printing a value in a message, say) meets a deep document.
std::size_t too_deep(std::string_view text) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::string_view::npos;
}

// The key of a well-formed document's object member, raw as between its quotes, decoded: "\u0074itle" is "title".
std::string decoded_key(std::string_view raw) {
  if (raw.find('\\') == std::string_view::npos) return std::string(raw);
  std::string quoted_key(1, '"');
  quoted_key.append(raw).push_back('"');
  return Json::parse(quoted_key).get<std::string>();
}

struct DuplicateKey {
  std::size_t at;  // the second occurrence's opening quote
  std::string key;
};

// The first key that an object of `text` (already parsed, so well-formed; every step is bounded all the same, so
// that a text nlohmann read otherwise than this scan does stops the scan instead of overrunning it) gives twice.
// nlohmann keeps the last value silently; a file that says "exposure" twice has a mistake in one of the two, and the
// reader cannot know which.
std::optional<DuplicateKey> duplicate_key(std::string_view text) {
  struct Container {
    bool object;
    bool expect_key;
    std::set<std::string> keys;
  };
  std::vector<Container> open;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      const std::size_t start = i;
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      if (i >= text.size()) break;
      if (!open.empty() && open.back().object && open.back().expect_key) {
        open.back().expect_key = false;
        std::string key = decoded_key(text.substr(start + 1, i - start - 1));
        if (!open.back().keys.insert(key).second) return DuplicateKey{start, std::move(key)};
      }
    } else if (c == '{' || c == '[') {
      open.push_back({c == '{', c == '{', {}});
    } else if (c == '}' || c == ']') {
      if (open.empty()) break;
      open.pop_back();
    } else if (c == ',' && !open.empty() && open.back().object) {
      open.back().expect_key = true;
    }
  }
  return std::nullopt;
}

}  // namespace

Result<Json> parse_json(std::string_view text, const fs::path& file) {
  // nlohmann takes a NUL byte for the end of the text: "[1]\0anything" would read as [1], the rest unseen by it
  // but not by the scans of the raw text that trust what it accepted.
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    return error_at(place(text, nul, file), "syntax error: a NUL byte, which JSON text cannot hold");
  if (const std::size_t at = too_deep(text); at != std::string_view::npos)
    return error_at(place(text, at, file),
                    "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels of [ ] and { }");
  try {
    Json doc = Json::parse(text.begin(), text.end());
    if (const auto twice = duplicate_key(text))
      return error_at(place(text, twice->at, file), "key " + quote_input(twice->key) + " appears twice in one object");
    return doc;
  } catch (const Json::parse_error& e) {
    // e.byte is 1-based, just past the offending character.
    const FileLoc where = place(text, e.byte == 0 ? 0 : static_cast<std::size_t>(e.byte - 1), file);
    // nlohmann's "[json.exception.parse_error.101] parse error at line L, column C: " goes: FileLoc says where.
    std::string problem = e.what();
    if (const std::size_t colon = problem.find(": "); colon != std::string::npos) problem = problem.substr(colon + 2);
    problem = printable_message(problem, kQuotedInputChars * 2);
    return error_at(where, problem.rfind("syntax error", 0) == 0 ? problem : "syntax error: " + problem);
  } catch (const Json::exception& e) {
    // A number beyond double's range (1e400) is nlohmann's out_of_range 406: "number overflow parsing '1e400'".
    std::string problem = e.what();
    if (const std::size_t bracket = problem.find("] "); bracket != std::string::npos)
      problem = problem.substr(bracket + 2);
    return error_at(file.string(), printable_message(problem, kQuotedInputChars * 2));
  }
}

std::string Range::interval() const {
  std::string s(open_min ? "(" : "[");  // appended, not +: GCC 12's false -Wrestrict
  return s.append(number_text(min)).append(", ").append(number_text(max)).append(open_max ? ")" : "]");
}

std::string Range::text() const {
  if (max == std::numeric_limits<double>::infinity())
    return std::string(open_min ? "> " : ">= ").append(number_text(min));
  return std::string("in ").append(interval());
}

JsonReader::JsonReader(fs::path file, RangeWording wording)
    : file_(file.string()), folder_(file.parent_path()), wording_(wording) {}

void JsonReader::fail(const std::string& path, const std::string& problem) {
  if (!error_) error_ = Error{file_ + ": " + (path.empty() ? "" : path + ": ") + problem};
}

std::string JsonReader::child(const std::string& path, const std::string& key) {
  // A key a schema could name is shown bare ("pieces[0].texture"); any other (a typo with a line break, a
  // 500 KB key) quoted, escaped and cut as quote_input does, in brackets.
  const bool plain = !key.empty() && key.size() <= kQuotedInputChars && std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
  if (!plain) return path + "[" + quote_input(key) + "]";
  return path.empty() ? key : path + "." + key;
}

std::string JsonReader::element(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

const Json* JsonReader::member(const Json* object, const std::string& key) {
  if (!object) return nullptr;
  const auto it = object->find(key);
  return it == object->end() ? nullptr : &*it;
}

std::string JsonReader::range_problem(const std::string& shown, const Range& range) const {
  if (wording_ == RangeWording::kOutOfRange) return shown + " is out of range " + range.interval();
  return "must be " + range.text() + ", got " + shown;
}

const Json* JsonReader::document(const Json& doc, const std::string& what, const std::string& format,
                                 const std::vector<std::string>& allowed) {
  if (failed()) return nullptr;
  if (!doc.is_object()) {
    fail("", what + " is a JSON object {...}, not " + json_described(doc));
    return nullptr;
  }
  const Json* top = object(doc, "", allowed);
  const Json* given = member(top, "format");
  if (top && !given)
    fail("format", "missing: " + what + " starts with \"format\": \"" + format + "\"");
  else if (top && *given != format)
    fail("format", json_shown(*given) + " is not a format this urushi reads (\"" + format + "\")");
  return failed() ? nullptr : top;
}

const Json* JsonReader::object(const Json& value, const std::string& path, const std::vector<std::string>& allowed) {
  if (failed()) return nullptr;
  if (!value.is_object()) {
    fail(path, "expected an object {...}, got " + json_described(value));
    return nullptr;
  }
  for (const auto& [key, unused] : value.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const auto guess = nearest_word(key, allowed);
    const std::string shown = quote_input(key, kQuotedInputChars, '\'');
    fail(child(path, key), guess ? "unknown key " + shown + " (did you mean '" + *guess + "'?)"
                                 : "unknown key " + shown + " (allowed: " + joined(allowed) + ")");
    return nullptr;
  }
  return &value;
}

const Json* JsonReader::sub_object(const Json* object, const std::string& path, const std::string& key,
                                   const std::vector<std::string>& allowed) {
  const Json* v = member(object, key);
  return v ? this->object(*v, child(path, key), allowed) : nullptr;
}

const Json* JsonReader::array(const Json* object, const std::string& path, const std::string& key,
                              std::size_t min_count, std::size_t max_count, const std::string& what) {
  const Json* v = member(object, key);
  return v && array_value(*v, child(path, key), min_count, max_count, what) ? v : nullptr;
}

bool JsonReader::array_value(const Json& value, const std::string& path, std::size_t min_count, std::size_t max_count,
                             const std::string& what) {
  if (failed()) return false;
  if (!value.is_array() || value.size() < min_count || value.size() > max_count)
    fail(path, "expected an array of " + std::to_string(min_count) + " to " + std::to_string(max_count) + " " + what +
                   ", got " + json_described(value));
  return !failed();
}

void JsonReader::integer_value(const Json& v, const std::string& path, long long min, long long max, int& out) {
  if (failed()) return;
  if (!v.is_number_integer()) return fail(path, "expected a whole number, got " + json_described(v));
  // Unsigned values beyond long long are out of range either way.
  const bool too_big = v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(max);
  const long long n = too_big ? max : v.get<long long>();
  if (too_big || n < min || n > max) {
    const std::string interval = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
    return fail(path, wording_ == RangeWording::kOutOfRange ? json_shown(v) + " is out of range " + interval
                                                            : "must be in " + interval + ", got " + json_shown(v));
  }
  out = static_cast<int>(n);
}

void JsonReader::integer(const Json* object, const std::string& path, const std::string& key, long long min,
                         long long max, int& out) {
  if (const Json* v = member(object, key)) integer_value(*v, child(path, key), min, max, out);
}

void JsonReader::boolean(const Json* object, const std::string& path, const std::string& key, bool& out) {
  const Json* v = member(object, key);
  if (!v || failed()) return;
  if (!v->is_boolean()) return fail(child(path, key), "expected true or false, got " + json_described(*v));
  out = v->get<bool>();
}

void JsonReader::text(const Json* object, const std::string& path, const std::string& key, std::size_t max_bytes,
                      bool one_line, std::string& out) {
  const Json* v = member(object, key);
  if (!v || failed()) return;
  const std::string where = child(path, key);
  if (!v->is_string()) return fail(where, "expected a string, got " + json_described(*v));
  const std::string& s = v->get_ref<const std::string&>();
  if (s.size() > max_bytes)
    return fail(where, "too long: " + std::to_string(s.size()) + " bytes, at most " + std::to_string(max_bytes));
  if (one_line && s.find_first_of("\r\n") != std::string::npos) return fail(where, "must be one line");
  out = s;
}

void JsonReader::choice(const Json* object, const std::string& path, const std::string& key,
                        const std::vector<std::string>& names, int& out) {
  const Json* v = member(object, key);
  if (!v || failed()) return;
  const std::string where = child(path, key);
  if (!v->is_string()) return fail(where, "expected one of " + joined(names) + ", got " + json_described(*v));
  const std::string& s = v->get_ref<const std::string&>();
  const auto it = std::find(names.begin(), names.end(), s);
  if (it != names.end()) {
    out = static_cast<int>(it - names.begin());
    return;
  }
  const auto guess = nearest_word(s, names);
  fail(where, quote_input(s, kQuotedInputChars, '\'') + " is not one of " + joined(names) +
                  (guess ? " (did you mean '" + *guess + "'?)" : ""));
}

void JsonReader::colour(const Json* object, const std::string& path, const std::string& key, glm::vec3& out,
                        const std::string& shape) {
  const Json* v = member(object, key);
  if (!v || failed()) return;
  const std::string where = child(path, key);
  const std::string expected = "expected a colour \"#rrggbb\" (sRGB) or [r, g, b] (linear), got ";
  if (v->is_string()) {
    const auto c = parse_srgb_hex(v->get_ref<const std::string&>());
    if (!c) return fail(where, expected + json_shown(*v));
    out = *c;
    return;
  }
  if (!v->is_array()) return fail(where, expected + json_described(*v));
  numbers_value(*v, where, Range{0.0, 1.0}, out, shape);
}

void JsonReader::file_value(const Json& v, const std::string& path, const std::string& what, fs::path& out) {
  if (failed()) return;
  if (!v.is_string() || v.get_ref<const std::string&>().empty())
    return fail(path, "expected " + what + " path, got " + json_described(v));
  const fs::path given = v.get<std::string>();
  const fs::path resolved = (given.is_absolute() ? given : folder_ / given).lexically_normal();
  std::error_code ec;
  if (!fs::exists(resolved, ec))
    return fail(path, "no such file " + quote_input(given.string(), kQuotedInputChars, '\'') + " (looked for " +
                          printable_message(resolved.string(), 2 * kQuotedInputChars) + ")");
  if (!fs::is_regular_file(resolved, ec))
    return fail(path, quote_input(given.string(), kQuotedInputChars, '\'') + " is not a regular file");
  out = resolved;
}

void JsonReader::file(const Json* object, const std::string& path, const std::string& key, const std::string& what,
                      fs::path& out) {
  if (const Json* v = member(object, key)) file_value(*v, child(path, key), what, out);
}

}  // namespace urushi
