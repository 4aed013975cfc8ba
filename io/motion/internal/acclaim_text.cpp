#include "io/motion/internal/acclaim_text.hpp"

#include <charconv>
#include <cmath>

namespace mv::io::internal {

std::string_view strip_utf8_bom(std::string_view text) {
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

bool LineReader::next(TextLine& line) {
  if (done_) return false;
  if (rest_.empty()) {
    // A final terminator does not start another line.
    done_ = true;
    return false;
  }
  std::size_t end = 0;
  while (end < rest_.size() && !is_line_end(rest_[end])) ++end;
  std::string_view text = rest_.substr(0, end);
  if (end == rest_.size()) {
    rest_ = {};
    done_ = true;
  } else {
    const bool crlf = rest_[end] == '\r' && end + 1 < rest_.size() && rest_[end + 1] == '\n';
    rest_.remove_prefix(end + (crlf ? 2 : 1));
  }
  if (const std::size_t hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
  line.number = ++number_;
  line.text = text;
  return true;
}

std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t begin = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > begin) tokens.push_back(line.substr(begin, i - begin));
  }
  return tokens;
}

NumberStatus parse_finite(std::string_view token, double& value) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
  if (ec != std::errc() || ptr != end) return NumberStatus::not_a_number;
  if (!std::isfinite(value)) return NumberStatus::not_finite;
  return NumberStatus::ok;
}

std::string_view describe(NumberStatus status) {
  switch (status) {
    case NumberStatus::ok:
      return "is a number";
    case NumberStatus::not_a_number:
      return "is not a number";
    case NumberStatus::out_of_range:
      return "is out of range";
    case NumberStatus::not_finite:
      return "is not finite (NaN or Inf)";
  }
  return "is not a number";
}

}  // namespace mv::io::internal
