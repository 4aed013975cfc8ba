#include "io/labels/labels_csv.hpp"

#include <charconv>
#include <sstream>

#include "io/motion/motion_file.hpp"
#include "io/motion/parse_error.hpp"

namespace mv::io {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::stringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::int64_t frame(const std::string& text, const std::string& source, long line, const char* column) {
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < 0) {
    throw ParseError(source, line,
                     std::string(column) + " '" + text + "' is not a frame number; expected an integer >= 0");
  }
  return value;
}

}  // namespace

LabelsFile parse_labels_csv(const std::string& text, const std::string& source) {
  LabelsFile file;
  std::stringstream in(text);
  std::string line;
  long number = 0;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (line.empty()) continue;
    const std::vector<std::string> fields = split(line);
    if (columns == 0) {
      const bool base =
          fields.size() >= 3 && fields[0] == "session" && fields[1] == "start_frame" && fields[2] == "end_frame";
      file.has_label = base && fields.size() == 4 && fields[3] == "label";
      file.has_primitive_behavior = base && fields.size() == 5 && fields[3] == "primitive" && fields[4] == "behavior";
      if (!base || !(fields.size() == 3 || file.has_label || file.has_primitive_behavior)) {
        throw ParseError(source, number,
                         "unexpected header '" + line +
                             "'; expected session,start_frame,end_frame[,label] or "
                             "session,start_frame,end_frame,primitive,behavior");
      }
      columns = fields.size();
      continue;
    }
    if (fields.size() != columns) {
      throw ParseError(source, number,
                       "row has " + std::to_string(fields.size()) + " fields; expected " + std::to_string(columns));
    }
    LabelRow row{fields[0], frame(fields[1], source, number, "start_frame"),
                 frame(fields[2], source, number, "end_frame"), columns >= 4 ? fields[3] : std::string(),
                 columns == 5 ? fields[4] : std::string()};
    if (row.end_frame <= row.start_frame) {
      throw ParseError(source, number,
                       "end_frame " + fields[2] + " is not after start_frame " + fields[1] +
                           "; expected a half-open range [start, end)");
    }
    file.rows.push_back(std::move(row));
  }
  if (columns == 0) throw ParseError(source, 0, "empty labels file; expected a header line");
  return file;
}

LabelsFile read_labels_csv(const std::string& path) { return parse_labels_csv(read_file_bytes(path), path); }

std::vector<LabelRow> rows_for_stream(const LabelsFile& file, const std::string& session, const std::string& stream,
                                      bool single_stream_session) {
  std::vector<LabelRow> rows;
  const std::string full = session + "/" + stream;
  for (const LabelRow& row : file.rows) {
    if (row.stream_key == full || (single_stream_session && row.stream_key == session)) rows.push_back(row);
  }
  return rows;
}

}  // namespace mv::io
