#pragma once
// Strict, locale-independent number parsing for CSV cells, config values and option values:
// the whole text must be the number (no units, no trailing garbage).

#include <cstdint>
#include <string>
#include <string_view>

namespace orbitctl {

// Leading and trailing spaces and tabs removed.
[[nodiscard]] std::string_view trim(std::string_view text);

enum class NumberStatus {
  ok,            // a finite number
  not_a_number,  // empty, not a number, or trailing characters
  non_finite,    // "nan", "inf", or a magnitude beyond double range
};

struct ParsedDouble {
  NumberStatus status = NumberStatus::not_a_number;
  double value = 0.0;
};

// Decimal or scientific notation, optional sign. `text` is used as it is (trim first).
[[nodiscard]] ParsedDouble parse_double(std::string_view text);

struct ParsedInteger {
  bool ok = false;        // an integer literal (optional sign, digits only)
  bool in_range = false;  // and it fits in int64
  std::int64_t value = 0;
};

[[nodiscard]] ParsedInteger parse_integer(std::string_view text);

// The shortest text that reads back as `value` (for echoing numbers the user wrote).
[[nodiscard]] std::string format_exact(double value);

// `value` with `digits` significant digits (for derived quantities in messages).
[[nodiscard]] std::string format_significant(double value, int digits = 6);

}  // namespace orbitctl
