// BVH reader: one pass over the text, hierarchy by tokens (arguments on the keyword's
// line), motion by lines. Writer: bvh_writer.cpp.

#include "io/motion/bvh.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "io/motion/internal/parse_number.hpp"
#include "io/motion/internal/text_cursor.hpp"
#include "io/motion/motion_file.hpp"

namespace mv::io {

namespace {

using internal::equals_ignoring_case;
using internal::NumberStatus;
using internal::TextCursor;

constexpr const char* kChannelList = "one of Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation";

/// A token as quoted in an error message: printable, at most 40 characters.
std::string quote(std::string_view token, std::string_view when_empty) {
  if (token.empty()) return std::string(when_empty);
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > 40) out += "...";
  return out + "'";
}

std::string number_problem(NumberStatus status) {
  switch (status) {
    case NumberStatus::not_finite:
      return "is not finite";
    case NumberStatus::out_of_range:
      return "is out of range";
    default:
      return "is not a number";
  }
}

/// The channel name spelled in any letter case ("XROTATION", "xrotation").
std::optional<ChannelType> channel_from_token(std::string_view token) {
  for (int i = 0; i < 6; ++i) {
    const auto type = static_cast<ChannelType>(i);
    if (equals_ignoring_case(token, to_string(type))) return type;
  }
  return std::nullopt;
}

/// An open ROOT/JOINT/End Site block of the hierarchy.
struct Block {
  int joint = -1;  // index into joints; -1 for an End Site
  int owner = -1;  // the joint an End Site belongs to
  long open_line = 0;
  bool brace_open = false;
  bool has_offset = false;
  bool has_channels = false;
  bool has_children = false;
  bool has_end_site = false;
};

class BvhParser {
 public:
  BvhParser(std::string_view text, const std::string& source) : cursor_(text), source_(source) {}

  Motion parse() {
    parse_hierarchy();
    parse_motion_header();
    parse_frames();
    Motion motion;
    motion.skeleton.joints = std::move(joints_);
    motion.frames = std::move(frames_);
    motion.frame_time_s = frame_time_s_;
    try {
      motion.skeleton.validate();
    } catch (const std::invalid_argument& error) {
      throw ParseError(source_, 0, std::string("inconsistent skeleton: ") + error.what());
    }
    return motion;
  }

 private:
  [[noreturn]] void fail(long line, const std::string& message) const { throw ParseError(source_, line, message); }

  std::string describe(const Block& block) const {
    if (block.joint < 0) return "End Site of joint '" + joints_[block.owner].name + "'";
    return "joint '" + joints_[block.joint].name + "'";
  }

  // ---- hierarchy ----

  void parse_hierarchy() {
    std::string_view token = cursor_.next_token();
    if (!equals_ignoring_case(token, "HIERARCHY")) {
      fail(cursor_.line(),
           "found " + quote(token, "an empty file") + ", expected HIERARCHY as the first word of a BVH file");
    }
    token = cursor_.next_token();
    if (!equals_ignoring_case(token, "ROOT")) {
      fail(cursor_.line(), "found " + quote(token, "the end of the file") + " after HIERARCHY, expected 'ROOT name'");
    }
    begin_joint(-1);
    while (!stack_.empty()) {
      token = cursor_.next_token();
      const long line = cursor_.line();
      Block& block = stack_.back();
      if (token.empty()) {
        fail(line, "file ends inside " + describe(block) + " opened at line " + std::to_string(block.open_line) +
                       ", expected '}' (unbalanced braces or truncated file)");
      }
      if (token == "{") {
        if (block.brace_open)
          fail(line, "a second '{' in " + describe(block) + ", expected OFFSET, CHANNELS, JOINT, End Site or '}'");
        block.brace_open = true;
        continue;
      }
      if (!block.brace_open) {
        fail(line, "found " + quote(token, "") + " after the name of " + describe(block) + ", expected '{'");
      }
      if (token == "}") {
        close_block(line);
      } else if (equals_ignoring_case(token, "OFFSET")) {
        parse_offset(block, line);
      } else if (equals_ignoring_case(token, "CHANNELS")) {
        parse_channels(block, line);
      } else if (equals_ignoring_case(token, "JOINT") && block.joint >= 0) {
        block.has_children = true;
        begin_joint(block.joint);
      } else if (equals_ignoring_case(token, "End") && block.joint >= 0) {
        begin_end_site(block, line);
      } else if (equals_ignoring_case(token, "MOTION")) {
        fail(line, "MOTION inside " + describe(block) + " opened at line " + std::to_string(block.open_line) +
                       ", expected '}' first (unbalanced braces)");
      } else {
        fail(line, "unexpected " + quote(token, "") + " in " + describe(block) + ", expected " +
                       (block.joint >= 0 ? "OFFSET, CHANNELS, JOINT, End Site or '}'" : "OFFSET or '}'"));
      }
    }
    token = cursor_.next_token();
    const long line = cursor_.line();
    if (token.empty()) fail(line, "file ends after the hierarchy, expected MOTION");
    if (token == "}") fail(line, "'}' without a matching '{' (unbalanced braces), expected MOTION");
    if (equals_ignoring_case(token, "ROOT")) fail(line, "a second ROOT; only one root is supported, expected MOTION");
    if (!equals_ignoring_case(token, "MOTION"))
      fail(line, "found " + quote(token, "") + " after the hierarchy, expected MOTION");
    expect_line_end("MOTION");
  }

  void begin_joint(int parent) {
    const long line = cursor_.line();
    std::string_view name = cursor_.rest_of_line();
    bool brace_open = false;
    if (!name.empty() && name.back() == '{') {  // "JOINT name {" on one line
      brace_open = true;
      name.remove_suffix(1);
      while (!name.empty() && internal::is_blank(name.back())) name.remove_suffix(1);
    }
    if (name.empty())
      fail(line,
           std::string(parent < 0 ? "ROOT" : "JOINT") + " without a name, expected a joint name on the same line");
    const auto [it, inserted] = name_lines_.emplace(std::string(name), line);
    if (!inserted) {
      fail(line, "duplicate joint name " + quote(name, "") + " (first defined at line " + std::to_string(it->second) +
                     "), expected unique joint names");
    }
    Joint joint;
    joint.name = std::string(name);
    joint.parent = parent;
    joint.first_channel = column_count_;
    joints_.push_back(std::move(joint));
    Block block;
    block.joint = static_cast<int>(joints_.size()) - 1;
    block.open_line = line;
    block.brace_open = brace_open;
    stack_.push_back(block);
  }

  void begin_end_site(Block& block, long line) {
    const std::string_view site = cursor_.token_on_line();
    if (!equals_ignoring_case(site, "Site")) fail(line, "found 'End " + std::string(site) + "', expected 'End Site'");
    if (block.has_end_site) fail(line, "a second End Site in " + describe(block) + ", expected at most one");
    const bool brace_open = cursor_.rest_of_line() == "{";
    block.has_end_site = true;
    Block site_block;
    site_block.owner = block.joint;
    site_block.open_line = line;
    site_block.brace_open = brace_open;
    stack_.push_back(site_block);
  }

  void close_block(long line) {
    const Block block = stack_.back();
    if (!block.has_offset) {
      fail(line, describe(block) + " (opened at line " + std::to_string(block.open_line) +
                     ") has no OFFSET, expected 'OFFSET x y z' before '}'");
    }
    stack_.pop_back();
  }

  void parse_offset(Block& block, long line) {
    if (block.has_offset) fail(line, "a second OFFSET in " + describe(block) + ", expected one");
    Eigen::Vector3d offset;
    for (int i = 0; i < 3; ++i) {
      cursor_.skip_blanks();
      if (cursor_.at_line_end()) {
        fail(line, "OFFSET has " + std::to_string(i) + " numbers, expected 3 ('OFFSET x y z')");
      }
      const char* p = cursor_.position();
      const NumberStatus status = internal::parse_double(p, cursor_.end(), offset[i]);
      if (status != NumberStatus::ok) {
        const std::string_view token = cursor_.token_on_line();
        fail(line, "OFFSET value " + quote(token, "") + " " + number_problem(status) + ", expected a finite number");
      }
      cursor_.set_position(p);
    }
    cursor_.skip_blanks();
    if (!cursor_.at_line_end()) {
      fail(line,
           "OFFSET has more than 3 numbers (" + quote(cursor_.token_on_line(), "") + "), expected 'OFFSET x y z'");
    }
    block.has_offset = true;
    if (block.joint >= 0) {
      joints_[block.joint].offset = offset;
    } else {
      joints_[block.owner].end_site = offset;
    }
  }

  void parse_channels(Block& block, long line) {
    if (block.joint < 0) fail(line, "CHANNELS in " + describe(block) + ", expected only OFFSET in an End Site");
    if (block.has_channels) fail(line, "a second CHANNELS in " + describe(block) + ", expected one");
    if (block.has_children) {
      fail(line,
           "CHANNELS of " + describe(block) + " after its first child JOINT, expected CHANNELS before the children");
    }
    const std::string_view count_token = cursor_.token_on_line();
    long declared = -1;
    const auto [next, error] = std::from_chars(count_token.data(), count_token.data() + count_token.size(), declared);
    if (count_token.empty() || error != std::errc() || next != count_token.data() + count_token.size() ||
        declared < 0) {
      fail(line, "CHANNELS count " + quote(count_token, "missing") +
                     " is not a non-negative integer, expected 'CHANNELS n name...'");
    }
    Joint& joint = joints_[block.joint];
    long listed = 0;
    for (std::string_view name = cursor_.token_on_line(); !name.empty(); name = cursor_.token_on_line()) {
      ++listed;
      const std::optional<ChannelType> type = channel_from_token(name);
      if (!type) fail(line, "unknown channel name " + quote(name, "") + ", expected " + kChannelList);
      if (std::find(joint.channels.begin(), joint.channels.end(), *type) != joint.channels.end()) {
        fail(line, "channel " + quote(name, "") + " listed twice for " + describe(block) +
                       ", expected each channel at most once");
      }
      joint.channels.push_back(*type);
    }
    if (listed != declared) {
      fail(line, "CHANNELS declares " + std::to_string(declared) + " channels but lists " + std::to_string(listed) +
                     ", expected " + std::to_string(declared) + " channel names on the same line");
    }
    column_count_ += static_cast<int>(listed);
    block.has_channels = true;
  }

  void expect_line_end(const std::string& after) {
    cursor_.skip_blanks();
    if (!cursor_.at_line_end()) {
      fail(cursor_.line(),
           "unexpected " + quote(cursor_.token_on_line(), "") + " after " + after + ", expected the end of the line");
    }
  }

  // ---- motion header ----

  /// Matches the words of a label ("Frame Time") at the cursor, case-insensitively, and an
  /// optional ':' after it; on failure the cursor does not move.
  bool match_label(std::initializer_list<std::string_view> words) {
    const char* saved = cursor_.position();
    for (std::string_view word : words) {
      cursor_.skip_blanks();
      const char* p = cursor_.position();
      if (cursor_.remaining() < word.size() || !equals_ignoring_case({p, word.size()}, word)) {
        cursor_.set_position(saved);
        return false;
      }
      const char* after = p + word.size();
      if (after != cursor_.end() && !internal::is_blank(*after) && !internal::is_line_end(*after) && *after != ':') {
        cursor_.set_position(saved);
        return false;
      }
      cursor_.set_position(after);
    }
    cursor_.skip_blanks();
    if (!cursor_.at_end() && *cursor_.position() == ':') cursor_.set_position(cursor_.position() + 1);
    return true;
  }

  void parse_motion_header() {
    bool have_frames = false;
    bool have_frame_time = false;
    while (!have_frames || !have_frame_time) {
      cursor_.skip_space();
      const long line = cursor_.line();
      const std::string expected =
          !have_frames ? (!have_frame_time ? "'Frames: count' and 'Frame Time: seconds'" : "'Frames: count'")
                       : "'Frame Time: seconds'";
      if (cursor_.at_end()) fail(line, "file ends after MOTION, expected " + expected);
      if (!have_frames && match_label({"Frames"})) {
        parse_frame_count(line);
        have_frames = true;
      } else if (!have_frame_time && match_label({"Frame", "Time"})) {
        parse_frame_time(line);
        have_frame_time = true;
      } else {
        fail(line, "found " + quote(cursor_.token_on_line(), "") + ", expected " + expected);
      }
    }
  }

  void parse_frame_count(long line) {
    const std::string_view token = cursor_.token_on_line();
    long long count = -1;
    const auto [next, error] = std::from_chars(token.data(), token.data() + token.size(), count);
    if (token.empty()) fail(line, "frame count missing, expected 'Frames: count'");
    if (error != std::errc() || next != token.data() + token.size()) {
      fail(line, "frame count " + quote(token, "") + " is not an integer, expected 'Frames: count'");
    }
    if (count <= 0) fail(line, "Frames: " + std::to_string(count) + ", expected at least one frame");
    expect_line_end("the frame count");
    declared_frames_ = count;
    frames_line_ = line;
  }

  void parse_frame_time(long line) {
    const std::string_view token = cursor_.token_on_line();
    const char* p = token.data();
    double seconds = 0.0;
    if (token.empty()) fail(line, "frame time missing, expected 'Frame Time: seconds'");
    const NumberStatus status = internal::parse_double(p, p + token.size(), seconds);
    if (status != NumberStatus::ok) {
      fail(line, "frame time " + quote(token, "") + " " + number_problem(status) + ", expected 'Frame Time: seconds'");
    }
    if (!(seconds > 0.0)) fail(line, "Frame Time: " + std::string(token) + ", expected a positive number of seconds");
    expect_line_end("the frame time");
    frame_time_s_ = seconds;
  }

  // ---- frames ----

  std::string channel_label(std::size_t column) const {
    for (const Joint& joint : joints_) {
      if (column < static_cast<std::size_t>(joint.first_channel) + joint.channels.size()) {
        return joint.name + "." + std::string(to_string(joint.channels[column - joint.first_channel]));
      }
    }
    return "?";
  }

  void parse_frames() {
    const std::size_t channels = static_cast<std::size_t>(column_count_);
    if (channels == 0) fail(frames_line_, "the hierarchy declares no channels, expected at least one CHANNELS entry");
    // Never trust the header for memory: a frame line of C values takes at least 2C bytes
    // (digit + separator each), so the rest of the text bounds the number of frames.
    const std::size_t byte_bound = (cursor_.remaining() + 1) / (2 * channels) + 1;
    const std::size_t capacity = static_cast<std::size_t>(
        std::min<unsigned long long>(static_cast<unsigned long long>(declared_frames_), byte_bound));
    frames_.resize(static_cast<Eigen::Index>(capacity), static_cast<Eigen::Index>(channels));
    std::size_t rows = 0;
    const char* const end = cursor_.end();
    for (;;) {
      cursor_.skip_space();
      if (cursor_.at_end()) break;
      const long line = cursor_.line();
      if (rows == static_cast<unsigned long long>(declared_frames_)) {
        fail(line, "more frame lines than 'Frames: " + std::to_string(declared_frames_) + "' (line " +
                       std::to_string(frames_line_) + "), expected exactly " + std::to_string(declared_frames_));
      }
      if (rows == capacity) {  // unreachable by the byte bound; kept so a mistake cannot overflow
        fail(line, "more frame lines than the file can hold, expected " + std::to_string(capacity));
      }
      float* out = frames_.data() + rows * channels;
      const char* p = cursor_.position();
      std::size_t count = 0;
      for (;;) {
        while (p != end && internal::is_blank(*p)) ++p;
        if (p == end || internal::is_line_end(*p)) break;
        if (count == channels) {
          cursor_.set_position(p);
          std::size_t extra = 0;
          while (!cursor_.token_on_line().empty()) ++extra;
          fail(line, "frame " + std::to_string(rows) + " has " + std::to_string(channels + extra) +
                         " values, expected " + std::to_string(channels) + " (one per channel)");
        }
        const NumberStatus status = internal::parse_float(p, end, out[count]);
        if (status != NumberStatus::ok) {
          cursor_.set_position(p);
          fail(line, "value " + std::to_string(count + 1) + " of frame " + std::to_string(rows) + " (" +
                         channel_label(count) + ") " + quote(cursor_.token_on_line(), "") + " " +
                         number_problem(status) + ", expected a finite decimal number");
        }
        ++count;
      }
      cursor_.set_position(p);
      if (count < channels) {
        fail(line, "frame " + std::to_string(rows) + " has " + std::to_string(count) + " values, expected " +
                       std::to_string(channels) + " (one per channel)" +
                       (cursor_.at_end() ? "; the file is truncated" : ""));
      }
      cursor_.skip_line_end();
      ++rows;
    }
    if (rows < static_cast<unsigned long long>(declared_frames_)) {
      fail(cursor_.line(), "file ends after " + std::to_string(rows) + " frame lines, expected " +
                               std::to_string(declared_frames_) + " as declared by 'Frames:' at line " +
                               std::to_string(frames_line_) + " (truncated file?)");
    }
    if (rows < capacity)
      frames_.conservativeResize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(channels));
  }

  TextCursor cursor_;
  const std::string& source_;
  std::vector<Joint> joints_;
  std::vector<Block> stack_;
  std::unordered_map<std::string, long> name_lines_;
  int column_count_ = 0;
  long long declared_frames_ = 0;
  long frames_line_ = 0;
  double frame_time_s_ = 0.0;
  FrameMatrix frames_;
};

}  // namespace

Motion parse_bvh(std::string_view text, const std::string& source_name) { return BvhParser(text, source_name).parse(); }

Motion read_bvh(const std::string& path) { return parse_bvh(read_file_bytes(path), path); }

}  // namespace mv::io
