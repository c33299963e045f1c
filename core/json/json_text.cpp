#include "core/json/json_text.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>

#include "core/image/colour.h"

namespace urushi {
namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string json_shown(const nlohmann::json& value) {
  std::string text = value.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

std::string json_described(const nlohmann::json& v) {
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array " + json_shown(v);
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean " + json_shown(v);
  return std::string("a ") + v.type_name() + " " + json_shown(v);
}

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

double shortest_decimal(float value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer - 1, value);
  (void)ec;
  *end = '\0';
  return std::strtod(buffer, nullptr);
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

std::optional<std::string> nearest_word(std::string_view word, const std::vector<std::string>& allowed) {
  std::optional<std::string> best;
  std::size_t best_distance = 3;
  for (const std::string& a : allowed) {
    const std::size_t d = edit_distance(word, a);
    if (d < best_distance && 2 * d < std::max(word.size(), a.size())) best = a, best_distance = d;
  }
  return best;
}

std::optional<glm::vec3> parse_srgb_hex(std::string_view s) {
  if (s.size() != 7 || s[0] != '#') return std::nullopt;
  unsigned code = 0;
  const auto [end, ec] = std::from_chars(s.data() + 1, s.data() + 7, code, 16);
  if (ec != std::errc() || end != s.data() + 7) return std::nullopt;
  return glm::vec3(srgb8_to_linear(static_cast<std::uint8_t>(code >> 16)),
                   srgb8_to_linear(static_cast<std::uint8_t>(code >> 8)),
                   srgb8_to_linear(static_cast<std::uint8_t>(code)));
}

std::optional<std::string> exact_srgb_hex(const glm::vec3& linear) {
  unsigned code = 0;
  for (int i = 0; i < 3; ++i) {
    const std::uint8_t s = linear_to_srgb8(linear[i]);
    if (srgb8_to_linear(s) != linear[i]) return std::nullopt;
    code = code << 8 | s;
  }
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%06x", code);
  return std::string(buffer);
}

std::string inline_short_arrays(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::size_t close = text[i] == '[' ? text.find(']', i) : std::string::npos;
    if (close == std::string::npos || text.find_first_of("[{", i + 1) < close) {
      out.push_back(text[i]);
      continue;
    }
    for (std::size_t j = i; j <= close; ++j) {
      if (text[j] == '\n') {
        while (j + 1 <= close && text[j + 1] == ' ') ++j;
        if (out.back() == ',') out.push_back(' ');
      } else {
        out.push_back(text[j]);
      }
    }
    i = close;
  }
  return out;
}

}  // namespace urushi
