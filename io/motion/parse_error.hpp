#pragma once
// The one error type of every motion-file reader: where (file, 1-based line) and what.
// what() reads "file:line: what is wrong, expected ..." ("file: ..." when no line applies).

#include <stdexcept>
#include <string>

namespace mv::io {

class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, long line, const std::string& message)
      : std::runtime_error(where(file, line) + message), file_(std::move(file)), line_(line) {}
  const std::string& file() const { return file_; }
  /// 1-based line of the problem; 0 when it concerns the whole file (e.g. cannot open).
  long line() const { return line_; }

 private:
  static std::string where(const std::string& file, long line) {
    std::string out = file;
    if (line > 0) out.append(":").append(std::to_string(line));
    return out.append(": ");
  }

  std::string file_;
  long line_;
};

}  // namespace mv::io
