#include "core/base/quote.h"

#include <cstdio>

namespace urushi {
namespace {

// Bytes of the UTF-8 sequence starting with `lead`; a stray continuation byte or an invalid lead counts as one
// byte, shown escaped, so that a cut never lands inside a sequence and broken UTF-8 stays visible.
std::size_t sequence_length(std::string_view text, std::size_t at) {
  const auto lead = static_cast<unsigned char>(text[at]);
  std::size_t length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
  if (length == 0 || at + length > text.size()) return 0;
  for (std::size_t i = 1; i < length; ++i)
    if ((static_cast<unsigned char>(text[at + i]) & 0xC0) != 0x80) return 0;
  return length;
}

void append_escaped_byte(std::string& out, unsigned char c) {
  switch (c) {
    case '\n':
      out += "\\n";
      return;
    case '\r':
      out += "\\r";
      return;
    case '\t':
      out += "\\t";
      return;
    default: {
      char buffer[5];
      std::snprintf(buffer, sizeof buffer, "\\x%02x", c);
      out += buffer;
    }
  }
}

void append_escaped(std::string& out, std::string_view text, std::size_t max_chars, char quote) {
  std::size_t chars = 0;
  for (std::size_t at = 0; at < text.size();) {
    if (chars == max_chars) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[at]);
    const std::size_t length = sequence_length(text, at);
    // C1 controls (U+0080..U+009F, such as the one-byte CSI) move a terminal's cursor as C0 ones do.
    const bool c1 = length == 2 && c == 0xC2 && static_cast<unsigned char>(text[at + 1]) < 0xA0;
    if (c1) {
      append_escaped_byte(out, c);
      append_escaped_byte(out, static_cast<unsigned char>(text[at + 1]));
      at += 2;
    } else if (length == 0 || c < 0x20 || c == 0x7F) {
      append_escaped_byte(out, c);
      ++at;
    } else if (quote != '\0' && (c == static_cast<unsigned char>(quote) || c == '\\')) {
      out.push_back('\\');
      out.push_back(static_cast<char>(c));
      ++at;
    } else {
      out.append(text.substr(at, length));
      at += length;
    }
    ++chars;
  }
}

}  // namespace

std::string quote_input(std::string_view input, std::size_t max_chars, char quote) {
  std::string out(1, quote);
  append_escaped(out, input, max_chars, quote);
  out.push_back(quote);
  return out;
}

std::string printable_message(std::string_view message, std::size_t max_chars) {
  std::string out;
  append_escaped(out, message, max_chars, '\0');
  return out;
}

}  // namespace urushi
