// Input shown inside a message. Every urushi error is one line a terminal prints as is, but the words it quotes
// come from the file that is wrong: a JSON key with a line break in it, an escape sequence that would recolour
// the operator's terminal, a 10 MB line of a response file. quote_input() is how a message shows such text: in double
// quotes, control characters and quotes escaped as in C ("\n", "\x1b", "\""), and cut to kQuotedInputChars
// characters (UTF-8 code points, never split) with "..." after the cut. printable_message() is the last guard,
// where a message is printed or drawn: control characters escaped and the whole cut to kMessageChars, so that
// a reader which forgot quote_input() still cannot break the one-line rule.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace urushi {

inline constexpr std::size_t kQuotedInputChars = 80;
inline constexpr std::size_t kMessageChars = 400;

// "\"text\"", escaped and cut as above; `quote` is the quotation mark (and the one escaped inside).
std::string quote_input(std::string_view input, std::size_t max_chars = kQuotedInputChars, char quote = '"');

// A word of a line-oriented format (OBJ, BRDF tables), in single quotes as those formats' messages show it.
inline std::string quote_token(std::string_view token) {
  return quote_input(token, kQuotedInputChars, '\'');
}

// `message` with control characters escaped (quotes left alone) and cut to `max_chars` code points with "...".
std::string printable_message(std::string_view message, std::size_t max_chars = kMessageChars);

}  // namespace urushi
