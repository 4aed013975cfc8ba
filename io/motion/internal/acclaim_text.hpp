#pragma once
// Text scanning shared by the ASF and AMC readers: LF, CRLF and bare-CR line ends, a
// leading UTF-8 byte-order mark, '#' comments, and finite numbers via std::from_chars.

#include <string_view>
#include <vector>

#include "io/motion/internal/parse_number.hpp"
#include "io/motion/internal/text_cursor.hpp"

namespace mv::io::internal {

/// `text` without a leading UTF-8 byte-order mark (EF BB BF).
std::string_view strip_utf8_bom(std::string_view text);

/// One line of text: its 1-based number and its content without terminator or comment.
struct TextLine {
  long number = 0;
  std::string_view text;
};

/// Splits text into lines on "\n", "\r\n" or "\r"; removes everything from '#' on.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : rest_(text) {}
  /// Fills `line` with the next line; false at the end of the text.
  bool next(TextLine& line);
  /// Number of the last line returned (0 before the first).
  long line_number() const { return number_; }

 private:
  std::string_view rest_;
  long number_ = 0;
  bool done_ = false;
};

/// Tokens of `line` separated by blanks.
std::vector<std::string_view> split_tokens(std::string_view line);

/// Parses the whole of `token` as a finite double (a leading '+' is accepted).
NumberStatus parse_finite(std::string_view token, double& value);

/// Text of a NumberStatus for error messages ("is not a number", ...).
std::string_view describe(NumberStatus status);

}  // namespace mv::io::internal
