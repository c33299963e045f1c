// The words and numbers urushi's JSON files (exhibits, nashiji coats, bracket sidecars) share in how they are
// read and written: values shown short in one-line messages, the type a value was instead of the expected one,
// the allowed word a typo most likely meant, colours as "#rrggbb" sRGB where that is exact, floats as their
// shortest decimal, and output with short arrays on one line. One place, so that every file reports its
// problems alike; json_reader.h reads a document against its schema with them.
#pragma once

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace urushi {

// A value as it appears in a message: compact, one line, at most 60 characters.
std::string json_shown(const nlohmann::json& value);
// "an object", "an array [1, 2]", "null", "a boolean true", "a string \"x\"", "a number 3" …
std::string json_described(const nlohmann::json& value);

// %g: the way numbers appear in messages.
std::string number_text(double value);
// "a, b, c".
std::string joined(const std::vector<std::string>& words);
// The allowed word a typo most likely meant: within two edits, and fewer than half the word's letters.
std::optional<std::string> nearest_word(std::string_view word, const std::vector<std::string>& allowed);

// The double whose decimal is the shortest that reads back to `value`, so that 0.6f is written 0.6 and not
// 0.60000002384.
double shortest_decimal(float value);

// "#rrggbb" (8-bit sRGB, as a colour picker gives it) as linear RGB; nullopt unless exactly that form.
std::optional<glm::vec3> parse_srgb_hex(std::string_view text);
// The "#rrggbb" whose decoding is exactly `linear`, or nullopt when no 8-bit sRGB colour is.
std::optional<std::string> exact_srgb_hex(const glm::vec3& linear);

// nlohmann puts every array element on a line of its own; a short array with no objects or arrays inside
// ([x, y, z], a colour, a size) reads better on one. Raw line breaks occur only between tokens in dump() output.
std::string inline_short_arrays(const std::string& text);

}  // namespace urushi
