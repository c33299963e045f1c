// Reading a JSON file against its schema, for every JSON format urushi reads (exhibits, nashiji coats, and the
// formats to come). parse_json turns the text into a document, or into one syntax error placed at
// "file:line:column" (FileLoc). A JsonReader then reads the document straight down the schema: each call names
// the value's place as a JSON path ("pieces[1].texture"), checks its type and range, and stores it in the
// caller's struct only when it is right, so an absent key leaves the struct's default. The first problem is
// kept as "<file>: <path>: <problem>" and turns every later call into a no-op, so a format's reader needs no
// error handling between calls and asks failed() once at the end. Objects refuse keys outside their allowed
// list, naming the nearest allowed key when the unknown one looks like a typo (nearest_word), so that a typo is
// an error and never a silently kept default. json_text.h holds the wording the messages share. A new format
// (an environment map, say) reads in a handful of lines:
//   Result<Json> doc = parse_json(text, file);
//   if (!doc) return doc.error();
//   JsonReader r(file, RangeWording::kMustBe);
//   const Json* top = r.document(*doc, "an environment map", "urushi-envmap 1", {"format", "image", "turn"});
//   r.file(top, "", "image", "an OpenEXR", map.image);
//   r.number(top, "", "turn", Range{-180, 180}, map.turn_deg);
//   if (r.failed()) return r.error();
#pragma once

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <glm/glm.hpp>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/result.h"
#include "core/json/json_text.h"

namespace urushi {

using Json = nlohmann::json;

// How deep arrays and objects may nest in any urushi JSON file; no format of ours needs more than a few levels.
inline constexpr int kMaxJsonDepth = 64;

// `text` as a JSON document, or "file:line:column: syntax error ..." at the character nlohmann stopped at, or
// at the bracket that nests deeper than kMaxJsonDepth; a number beyond double's range is an error too.
Result<Json> parse_json(std::string_view text, const std::filesystem::path& file);

// The numbers a value may take; either end open or closed, the top possibly infinite (non-finite values never
// hold). Stated once per key, so that the check and its message cannot disagree.
struct Range {
  double min = 0.0, max = std::numeric_limits<double>::infinity();
  bool open_min = false, open_max = false;

  bool holds(double v) const {
    return std::isfinite(v) && (open_min ? v > min : v >= min) && (open_max ? v < max : v <= max);
  }
  // "[0, 1]", "(0, 1]", "[0, inf)".
  std::string interval() const;
  // "in [0, 1]", "in (0, 1]", ">= 0", "> 0".
  std::string text() const;
};

// How a format words a number outside its range. Exhibit files say "500 is out of range [-90, 90]"; nashiji coat
// files, whose ranges have open ends, "must be > 0, got -3". A format picks one and keeps it.
enum class RangeWording { kOutOfRange, kMustBe };

class JsonReader {
 public:
  JsonReader(std::filesystem::path file, RangeWording wording);

  bool failed() const { return error_.has_value(); }
  Error error() const { return *error_; }
  // Where relative paths in the document resolve: the file's folder.
  const std::filesystem::path& folder() const { return folder_; }

  // Keeps "<file>: <path>: <problem>" unless a problem is kept already; an empty path leaves its part out.
  void fail(const std::string& path, const std::string& problem);

  // "path.key" ("key" at the top) and "path[index]".
  static std::string child(const std::string& path, const std::string& key);
  static std::string element(const std::string& path, std::size_t index);
  // The member `key` of `object`, or null when it is absent or `object` is null.
  static const Json* member(const Json* object, const std::string& key);

  // The document of a versioned format: an object of `allowed` keys whose "format" is `format`. `what` names
  // the format's document in messages ("an exhibit" is a JSON object {...}, ... starts with "format": ...).
  const Json* document(const Json& doc, const std::string& what, const std::string& format,
                       const std::vector<std::string>& allowed);
  // `value` as an object whose keys are all in `allowed`; null (and failed) otherwise.
  const Json* object(const Json& value, const std::string& path, const std::vector<std::string>& allowed);
  // The member `key` as such an object; null when it is absent or anything failed.
  const Json* sub_object(const Json* object, const std::string& path, const std::string& key,
                         const std::vector<std::string>& allowed);
  // The member `key` as an array of min_count to max_count elements, which messages call `what` ("pieces");
  // null when it is absent or anything failed.
  const Json* array(const Json* object, const std::string& path, const std::string& key, std::size_t min_count,
                    std::size_t max_count, const std::string& what);
  // The same check for an array already in hand.
  bool array_value(const Json& value, const std::string& path, std::size_t min_count, std::size_t max_count,
                   const std::string& what);

  // A number in `range`, stored times `scale` (a unit conversion: degrees given, radians kept).
  template <class T>
  void number_value(const Json& v, const std::string& path, Range range, T& out, double scale = 1.0) {
    if (failed()) return;
    if (!v.is_number()) return fail(path, "expected a number, got " + json_described(v));
    const double d = v.get<double>();
    if (!range.holds(d)) return fail(path, range_problem(json_shown(v), range));
    out = static_cast<T>(d * scale);
  }
  template <class T>
  void number(const Json* object, const std::string& path, const std::string& key, Range range, T& out,
              double scale = 1.0) {
    if (const Json* v = member(object, key)) number_value(*v, child(path, key), range, out, scale);
  }

  // A whole number in [min, max].
  void integer_value(const Json& v, const std::string& path, long long min, long long max, int& out);
  void integer(const Json* object, const std::string& path, const std::string& key, long long min, long long max,
               int& out);
  void boolean(const Json* object, const std::string& path, const std::string& key, bool& out);
  // A string of at most `max_bytes`; with `one_line`, without line breaks.
  void text(const Json* object, const std::string& path, const std::string& key, std::size_t max_bytes, bool one_line,
            std::string& out);
  // One of `names` (a string), stored as its index.
  void choice(const Json* object, const std::string& path, const std::string& key,
              const std::vector<std::string>& names, int& out);

  // A fixed count of numbers, each in `range`, stored only when all are right. `shape` names them in the
  // message for a value of the wrong kind or length ("expected 3 numbers [x, y, z], got ...").
  template <class Vec>
  void numbers_value(const Json& v, const std::string& path, Range range, Vec& out, const std::string& shape) {
    if (failed()) return;
    constexpr int n = Vec::length();
    if (!v.is_array() || v.size() != static_cast<std::size_t>(n))
      return fail(path, "expected " + std::to_string(n) + " numbers " + shape + ", got " + json_described(v));
    Vec values = out;
    for (int i = 0; i < n; ++i)
      number_value(v[static_cast<std::size_t>(i)], element(path, static_cast<std::size_t>(i)), range, values[i]);
    if (!failed()) out = values;
  }
  template <class Vec>
  void numbers(const Json* object, const std::string& path, const std::string& key, Range range, Vec& out,
               const std::string& shape) {
    if (const Json* v = member(object, key)) numbers_value(*v, child(path, key), range, out, shape);
  }

  // "#rrggbb" (sRGB, as a colour picker gives it) or [r, g, b] (linear, each in [0, 1]); `shape` as numbers'.
  void colour(const Json* object, const std::string& path, const std::string& key, glm::vec3& out,
              const std::string& shape = "[r, g, b]");

  // A path to a file that exists, relative to folder() unless absolute, stored resolved; `what` names it in
  // messages ("expected a texture path"). Whether the file decodes is for whoever reads it.
  void file_value(const Json& v, const std::string& path, const std::string& what, std::filesystem::path& out);
  void file(const Json* object, const std::string& path, const std::string& key, const std::string& what,
            std::filesystem::path& out);

 private:
  std::string range_problem(const std::string& shown, const Range& range) const;

  std::string file_;
  std::filesystem::path folder_;
  RangeWording wording_;
  std::optional<Error> error_;
};

}  // namespace urushi
