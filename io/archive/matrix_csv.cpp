#include "io/archive/matrix_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string_view>
#include <system_error>

#include "io/motion/parse_error.hpp"

namespace mv::io {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits a line at commas (or, when it has none, at runs of spaces).
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  if (line.find(',') != std::string_view::npos) {
    size_t start = 0;
    while (true) {
      const size_t comma = line.find(',', start);
      fields.push_back(trim(line.substr(start, comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
  } else {
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && is_space(line[i])) ++i;
      const size_t start = i;
      while (i < line.size() && !is_space(line[i])) ++i;
      if (i > start) fields.push_back(line.substr(start, i - start));
    }
  }
  return fields;
}

std::string shown(std::string_view field) {
  return field.size() > 40 ? std::string(field.substr(0, 40)) + "..." : std::string(field);
}

}  // namespace

namespace {

RowMatrixXd read_matrix_csv(std::istream& in, const std::string& file) {
  std::vector<double> values;
  Eigen::Index width = -1;
  Eigen::Index rows = 0;
  long line_number = 0;
  long first_line = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view text = trim(line);
    if (text.empty()) continue;
    const std::vector<std::string_view> fields = split_fields(text);
    if (width < 0) {
      width = static_cast<Eigen::Index>(fields.size());
      first_line = line_number;
    } else if (static_cast<Eigen::Index>(fields.size()) != width) {
      throw ParseError(file, line_number,
                       "expected " + std::to_string(width) + " values (as on line " + std::to_string(first_line) +
                           "), got " + std::to_string(fields.size()));
    }
    for (size_t c = 0; c < fields.size(); ++c) {
      const std::string_view f = fields[c];
      double value = 0;
      const char* begin = f.data();
      if (!f.empty() && f.front() == '+') ++begin;
      const auto [end, error] = std::from_chars(begin, f.data() + f.size(), value);
      if (f.empty() || error != std::errc() || end != f.data() + f.size() || !std::isfinite(value)) {
        throw ParseError(file, line_number,
                         "column " + std::to_string(c + 1) + ": expected a finite number, got '" + shown(f) + "'");
      }
      values.push_back(value);
    }
    ++rows;
  }
  if (rows == 0) throw ParseError(file, line_number, "no rows: expected one point per line");
  RowMatrixXd m(rows, width);
  std::copy(values.begin(), values.end(), m.data());
  return m;
}

}  // namespace

RowMatrixXd read_matrix_csv(const std::string& file) {
  if (file == "-") return read_matrix_csv(std::cin, "standard input");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ParseError(file, 0, "cannot open file");
  return read_matrix_csv(in, file);
}

std::vector<long> read_index_csv(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ParseError(file, 0, "cannot open file");
  std::vector<long> indices;
  long line_number = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    std::string text(trim(line));
    for (char& ch : text) {
      if (ch == ',') ch = ' ';
    }
    for (const std::string_view f : split_fields(text)) {
      long value = 0;
      const auto [end, error] = std::from_chars(f.data(), f.data() + f.size(), value);
      if (error != std::errc() || end != f.data() + f.size() || value < 0) {
        throw ParseError(file, line_number, "expected a non-negative integer index, got '" + shown(f) + "'");
      }
      indices.push_back(value);
    }
  }
  return indices;
}

void write_matrix_csv(const std::string& file, const Eigen::Ref<const RowMatrixXd>& matrix) {
  const bool to_stdout = file == "-";
  const std::string partial = to_stdout ? file : file + ".partial";
  {
    std::FILE* out = to_stdout ? stdout : std::fopen(partial.c_str(), "wb");
    if (!out) throw ParseError(file, 0, "cannot create " + partial);
    std::string line;
    char buffer[32];
    bool ok = true;
    for (Eigen::Index i = 0; i < matrix.rows() && ok; ++i) {
      line.clear();
      for (Eigen::Index j = 0; j < matrix.cols(); ++j) {
        if (j) line += ',';
        const auto result = std::to_chars(buffer, buffer + sizeof buffer, matrix(i, j));
        line.append(buffer, result.ptr);
      }
      line += '\n';
      ok = std::fwrite(line.data(), 1, line.size(), out) == line.size();
    }
    ok = (to_stdout ? std::fflush(out) == 0 : std::fclose(out) == 0) && ok;
    if (!ok) {
      if (!to_stdout) std::remove(partial.c_str());
      throw ParseError(file, 0, "cannot write " + partial);
    }
  }
  if (to_stdout) return;
  std::error_code error;
  std::filesystem::rename(partial, file, error);
  if (error) {
    std::remove(partial.c_str());
    throw ParseError(file, 0, "cannot rename " + partial + ": " + error.message());
  }
}

}  // namespace mv::io
