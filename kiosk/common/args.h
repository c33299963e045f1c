// A small command-line reader: `--name value` options and `--flag` switches, each allowed once, every one
// checked against the command's list so that a typo is an error rather than silently ignored. Both programs
// (`urushi`, `urushi-kiosk`) and the llvmpipe tools read their command lines with it (urushi::common).
#pragma once

#include <glm/glm.hpp>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace urushi::cli {

// A command's failure: the error's one line on stderr (through printable_message, core/base/quote.h), exit code 1.
int fail(const Error& error);

// Whether `--help` is among a command's arguments.
bool asks_for_help(const std::vector<std::string>& argv);

class Args {
 public:
  // `command` prefixes error messages ("urushi render"); `options` take a value, `flags` do not.
  static Result<Args> parse(const std::string& command, const std::vector<std::string>& argv,
                            const std::set<std::string>& options, const std::set<std::string>& flags);

  bool flag(const std::string& name) const { return flags_.count(name) != 0; }
  std::optional<std::string> text(const std::string& name) const;
  Result<int> integer(const std::string& name, int fallback, int min, int max) const;
  Result<float> number(const std::string& name, float fallback, float min, float max) const;
  Result<glm::vec3> vec3(const std::string& name, glm::vec3 fallback) const;
  Result<glm::ivec2> size(const std::string& name, glm::ivec2 fallback, int max) const;
  Error error(const std::string& name, const std::string& problem) const;

 private:
  std::string command_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

}  // namespace urushi::cli
