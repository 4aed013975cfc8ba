#pragma once
// A forward cursor over text that knows its 1-based line number. A line ends at "\n",
// "\r\n" or a lone "\r" (files mix them); blanks are space, tab, \v and \f.
// Used by the motion-file readers; no allocation, no copies.

#include <cstddef>
#include <string_view>

namespace mv::io::internal {

constexpr bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
constexpr bool is_line_end(char c) { return c == '\n' || c == '\r'; }

/// ASCII case-insensitive equality (keywords; channel names).
inline bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i];
    char y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

class TextCursor {
 public:
  explicit TextCursor(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {
    // A UTF-8 byte-order mark carries no content.
    if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") p_ += 3;
  }

  long line() const { return line_; }
  bool at_end() const { return p_ == end_; }
  const char* position() const { return p_; }
  const char* end() const { return end_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  void set_position(const char* p) { p_ = p; }

  /// Skips blanks, staying on the current line.
  void skip_blanks() {
    while (p_ != end_ && is_blank(*p_)) ++p_;
  }
  /// True at a line end or the end of the text (blanks not skipped).
  bool at_line_end() const { return p_ == end_ || is_line_end(*p_); }
  /// Consumes one line end ("\n", "\r\n" or "\r") if the cursor is on one.
  void skip_line_end() {
    if (p_ == end_) return;
    if (*p_ == '\r') {
      ++p_;
      if (p_ != end_ && *p_ == '\n') ++p_;
      ++line_;
    } else if (*p_ == '\n') {
      ++p_;
      ++line_;
    }
  }
  /// Skips blanks and whole blank lines; afterwards the cursor is on a token or at the end.
  void skip_space() {
    for (;;) {
      skip_blanks();
      if (p_ == end_ || !is_line_end(*p_)) return;
      skip_line_end();
    }
  }
  /// The next token on the current line (empty at the line end); the cursor moves past it.
  std::string_view token_on_line() {
    skip_blanks();
    const char* start = p_;
    while (p_ != end_ && !is_blank(*p_) && !is_line_end(*p_)) ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }
  /// The next token, on this line or a later one (empty at the end of the text).
  std::string_view next_token() {
    skip_space();
    return token_on_line();
  }
  /// The rest of the current line with surrounding blanks removed; the cursor stops at
  /// the line end (not consumed).
  std::string_view rest_of_line() {
    skip_blanks();
    const char* start = p_;
    const char* last = p_;
    while (p_ != end_ && !is_line_end(*p_)) {
      if (!is_blank(*p_)) last = p_ + 1;
      ++p_;
    }
    return {start, static_cast<std::size_t>(last - start)};
  }

 private:
  const char* p_;
  const char* end_;
  long line_ = 1;
};

}  // namespace mv::io::internal
