#pragma once
// The one exception type orbitctl uses for bad user input (a CSV cell, a config line, an
// option value). Its message is one complete sentence, already prefixed with where the
// problem is ("file:line:column: ..."), ready to print on stderr as it is.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace orbitctl {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "source:line:column: message" (line and column are 1-based).
[[nodiscard]] inline InputError located_error(std::string_view source, std::size_t line,
                                              std::size_t column, std::string_view message) {
  std::string text;
  text.reserve(source.size() + message.size() + 24);
  text.append(source);
  text.append(":").append(std::to_string(line));
  text.append(":").append(std::to_string(column));
  text.append(": ").append(message);
  return InputError(text);
}

// "source: message" for problems that belong to the whole file.
[[nodiscard]] inline InputError file_error(std::string_view source, std::string_view message) {
  std::string text(source);
  text.append(": ").append(message);
  return InputError(text);
}

}  // namespace orbitctl
