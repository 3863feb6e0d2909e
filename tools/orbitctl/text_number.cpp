#include "text_number.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace orbitctl {

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

namespace {
// std::from_chars rejects a leading '+'; accept it when a digit or '.' follows.
std::string_view strip_plus(std::string_view text) {
  if (text.size() >= 2 && text.front() == '+' && text[1] != '+' && text[1] != '-') {
    return text.substr(1);
  }
  return text;
}
}  // namespace

ParsedDouble parse_double(std::string_view text) {
  ParsedDouble out;
  const std::string_view body = strip_plus(text);
  if (body.empty()) return out;
  const char* const end = body.data() + body.size();
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(body.data(), end, value, std::chars_format::general);
  if (ptr != end) return out;  // garbage (or nothing parsed)
  if (ec == std::errc::result_out_of_range) {
    // Too large a magnitude is non-finite for our purposes; too small (a negative exponent
    // beyond the double range) is a legitimate zero.
    const auto e = body.find_first_of("eE");
    const bool tiny = e != std::string_view::npos && e + 1 < body.size() && body[e + 1] == '-';
    out.status = tiny ? NumberStatus::ok : NumberStatus::non_finite;
    return out;
  }
  if (ec != std::errc{}) return out;
  out.value = value;
  out.status = std::isfinite(value) ? NumberStatus::ok : NumberStatus::non_finite;
  return out;
}

ParsedInteger parse_integer(std::string_view text) {
  ParsedInteger out;
  const std::string_view body = strip_plus(text);
  if (body.empty()) return out;
  const char* const end = body.data() + body.size();
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(body.data(), end, value);
  if (ptr != end) return out;
  if (ec == std::errc::result_out_of_range) {
    out.ok = true;
    return out;
  }
  if (ec != std::errc{}) return out;
  out.ok = true;
  out.in_range = true;
  out.value = value;
  return out;
}

std::string format_exact(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string format_significant(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

}  // namespace orbitctl
