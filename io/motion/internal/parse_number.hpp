#pragma once
// Number tokens of motion files, parsed in place with std::from_chars (locale-free, no
// allocation). A token ends at a blank, a line end or the end of the text; anything
// else glued to the number ("1.5x", "1,5") makes the whole token not a number.

#include <charconv>
#include <cmath>
#include <system_error>

#include "io/motion/internal/text_cursor.hpp"

namespace mv::io::internal {

/// Why a token is not a usable number.
enum class NumberStatus { ok, not_a_number, out_of_range, not_finite };

namespace detail {

inline bool ends_token(const char* p, const char* end) { return p == end || is_blank(*p) || is_line_end(*p); }

/// A leading '+' is not accepted by from_chars but is written by some tools.
inline const char* skip_plus(const char* p, const char* end) {
  if (p != end && *p == '+' && p + 1 != end && p[1] != '-' && p[1] != '+') return p + 1;
  return p;
}

}  // namespace detail

/// Parses the number token at `p` (no leading blanks) into `value`; on ok `p` moves past it.
/// A float underflowing to a subnormal or zero is accepted (that is its nearest float);
/// overflow is out_of_range; nan/inf are not_finite.
inline NumberStatus parse_float(const char*& p, const char* end, float& value) {
  const char* start = detail::skip_plus(p, end);
  const auto [next, error] = std::from_chars(start, end, value);
  if (error == std::errc::invalid_argument || !detail::ends_token(next, end)) return NumberStatus::not_a_number;
  if (error == std::errc::result_out_of_range) {
    double wide = 0.0;
    const auto [wide_next, wide_error] = std::from_chars(start, end, wide);
    if (wide_error != std::errc() || wide_next != next || !(std::fabs(wide) < 1.0)) {
      return NumberStatus::out_of_range;
    }
    value = static_cast<float>(wide);
  }
  if (!std::isfinite(value)) return NumberStatus::not_finite;
  p = next;
  return NumberStatus::ok;
}

/// As parse_float, for doubles (offsets, frame time); underflow is out_of_range.
inline NumberStatus parse_double(const char*& p, const char* end, double& value) {
  const char* start = detail::skip_plus(p, end);
  const auto [next, error] = std::from_chars(start, end, value);
  if (error == std::errc::invalid_argument || !detail::ends_token(next, end)) return NumberStatus::not_a_number;
  if (error == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (!std::isfinite(value)) return NumberStatus::not_finite;
  p = next;
  return NumberStatus::ok;
}

}  // namespace mv::io::internal
