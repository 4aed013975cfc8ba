#include "io/motion/asf_amc.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "io/motion/internal/acclaim_dofs.hpp"
#include "io/motion/internal/acclaim_text.hpp"
#include "io/motion/motion_file.hpp"

namespace mv::io {

namespace {

using internal::equals_ignoring_case;
using internal::NumberStatus;

constexpr std::string_view kRootName = "root";

std::string quoted(std::string_view s) {
  // Built by appending: GCC 12's -Wrestrict misfires on "'" + std::string.
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('\'');
  out.append(s);
  out.push_back('\'');
  return out;
}

// ---------------------------------------------------------------------------------------
// ASF

struct RootSpec {
  long line = 0;
  std::vector<ChannelType> order;
  bool has_order = false;
  std::string axis_order = "XYZ";
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// Raw values in the file's angle unit.
  Eigen::Vector3d orientation = Eigen::Vector3d::Zero();
};

struct BoneSpec {
  long line = 0;  // of `begin`
  std::string name;
  std::optional<Eigen::Vector3d> direction;
  std::optional<double> length;
  /// Raw angles about X, Y, Z in the file's angle unit, and the order they compose in.
  std::optional<Eigen::Vector3d> axis_angles;
  std::string axis_order;
  std::vector<ChannelType> dofs;
  long name_line = 0;
};

struct HierarchyLine {
  long line = 0;
  std::vector<std::string> names;  // parent, then children
};

class AsfParser {
 public:
  AsfParser(std::string_view text, const std::string& source)
      : reader_(internal::strip_utf8_bom(text)), source_(source) {}

  Skeleton parse();

 private:
  enum class Section { none, ignored, units, root, bonedata, hierarchy };

  [[noreturn]] void fail(long line, const std::string& message) const { throw ParseError(source_, line, message); }
  double number(std::string_view token, std::string_view what) const;
  Eigen::Vector3d vector3(const std::vector<std::string_view>& tokens, std::size_t first, std::string_view what) const;
  void start_section(std::string_view keyword);
  void units_line(const std::vector<std::string_view>& tokens);
  void root_line(const std::vector<std::string_view>& tokens);
  void bonedata_line(const std::vector<std::string_view>& tokens);
  void hierarchy_line(const std::vector<std::string_view>& tokens);
  void finish_bone();
  Skeleton build() const;

  internal::LineReader reader_;
  const std::string& source_;
  long line_ = 0;
  Section section_ = Section::none;
  bool seen_units_ = false, seen_root_ = false, seen_bonedata_ = false, seen_hierarchy_ = false;
  double length_unit_ = 1.0;
  bool radians_ = false;
  RootSpec root_;
  std::vector<BoneSpec> bones_;
  std::unordered_map<std::string, std::size_t> bone_index_;
  std::optional<BoneSpec> open_bone_;
  bool in_hierarchy_block_ = false;
  bool hierarchy_closed_ = false;
  long hierarchy_begin_line_ = 0;
  std::vector<HierarchyLine> hierarchy_;
};

double AsfParser::number(std::string_view token, std::string_view what) const {
  double value = 0.0;
  const NumberStatus status = internal::parse_finite(token, value);
  if (status != NumberStatus::ok) {
    fail(line_, std::string(what) + " value " + quoted(token) + " " + std::string(internal::describe(status)) +
                    "; expected a finite number");
  }
  return value;
}

Eigen::Vector3d AsfParser::vector3(const std::vector<std::string_view>& tokens, std::size_t first,
                                   std::string_view what) const {
  if (tokens.size() < first + 3) {
    fail(line_, std::string(what) + " has " + std::to_string(tokens.size() - first) + " values; expected 3");
  }
  return {number(tokens[first], what), number(tokens[first + 1], what), number(tokens[first + 2], what)};
}

/// Parses an axis-order string such as "XYZ": a permutation of X, Y and Z.
std::optional<std::string> parse_axis_order(std::string_view token) {
  if (token.size() != 3) return std::nullopt;
  std::string order;
  for (char c : token) {
    const char upper = (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
    if (upper != 'X' && upper != 'Y' && upper != 'Z') return std::nullopt;
    if (order.find(upper) != std::string::npos) return std::nullopt;
    order.push_back(upper);
  }
  return order;
}

/// Parses one dof token: rx ry rz (and tx ty tz when translations are allowed).
std::optional<ChannelType> parse_dof(std::string_view token, bool allow_translation) {
  static constexpr std::pair<std::string_view, ChannelType> kDofs[] = {
      {"rx", ChannelType::Xrotation}, {"ry", ChannelType::Yrotation}, {"rz", ChannelType::Zrotation},
      {"tx", ChannelType::Xposition}, {"ty", ChannelType::Yposition}, {"tz", ChannelType::Zposition}};
  for (const auto& [name, type] : kDofs) {
    if (equals_ignoring_case(token, name) && (allow_translation || is_rotation(type))) return type;
  }
  return std::nullopt;
}

void AsfParser::start_section(std::string_view keyword) {
  auto once = [&](bool& seen) {
    if (seen) fail(line_, "second " + std::string(keyword) + " section; expected it once");
    seen = true;
  };
  if (open_bone_) {
    fail(line_, std::string(keyword) + " inside the bone begun at line " + std::to_string(open_bone_->line) +
                    "; expected 'end' first");
  }
  if (in_hierarchy_block_) {
    fail(line_, std::string(keyword) + " inside the :hierarchy block begun at line " +
                    std::to_string(hierarchy_begin_line_) + "; expected 'end' first");
  }
  if (keyword == ":units") {
    once(seen_units_);
    section_ = Section::units;
  } else if (keyword == ":root") {
    once(seen_root_);
    root_.line = line_;
    section_ = Section::root;
  } else if (keyword == ":bonedata") {
    once(seen_bonedata_);
    section_ = Section::bonedata;
  } else if (keyword == ":hierarchy") {
    once(seen_hierarchy_);
    section_ = Section::hierarchy;
  } else {
    // :version, :name, :documentation and sections other tools add carry nothing we use.
    section_ = Section::ignored;
  }
}

void AsfParser::units_line(const std::vector<std::string_view>& tokens) {
  const std::string_view key = tokens[0];
  if (key == "length") {
    if (tokens.size() != 2) fail(line_, "units 'length' needs one value; expected 'length 0.45'");
    length_unit_ = number(tokens[1], "units length");
    if (!(length_unit_ > 0.0)) {
      fail(line_, "units length = " + std::string(tokens[1]) + "; violated: length > 0");
    }
  } else if (key == "angle") {
    if (tokens.size() != 2) fail(line_, "units 'angle' needs one value; expected 'deg' or 'rad'");
    if (equals_ignoring_case(tokens[1], "deg") || equals_ignoring_case(tokens[1], "degrees")) {
      radians_ = false;
    } else if (equals_ignoring_case(tokens[1], "rad") || equals_ignoring_case(tokens[1], "radians")) {
      radians_ = true;
    } else {
      fail(line_, "unknown angle unit " + quoted(tokens[1]) + "; expected 'deg' or 'rad'");
    }
  } else if (key == "mass") {
    if (tokens.size() != 2) fail(line_, "units 'mass' needs one value; expected 'mass 1.0'");
    number(tokens[1], "units mass");  // validated, not used
  }
  // Other unit keys are not used by the method; ignored.
}

void AsfParser::root_line(const std::vector<std::string_view>& tokens) {
  const std::string_view key = tokens[0];
  if (key == "order") {
    root_.order.clear();
    for (std::size_t i = 1; i < tokens.size(); ++i) {
      const std::optional<ChannelType> dof = parse_dof(tokens[i], /*allow_translation=*/true);
      if (!dof) fail(line_, "unknown root dof " + quoted(tokens[i]) + "; expected TX TY TZ RX RY RZ");
      for (ChannelType seen : root_.order) {
        if (seen == *dof) fail(line_, "root dof " + quoted(tokens[i]) + " listed twice; expected each once");
      }
      root_.order.push_back(*dof);
    }
    root_.has_order = true;
  } else if (key == "axis") {
    if (tokens.size() != 2) fail(line_, "root 'axis' needs one order string; expected e.g. 'axis XYZ'");
    const std::optional<std::string> order = parse_axis_order(tokens[1]);
    if (!order) fail(line_, "root axis order " + quoted(tokens[1]) + "; expected a permutation of XYZ");
    root_.axis_order = *order;
  } else if (key == "position") {
    root_.position = vector3(tokens, 1, "root position");
  } else if (key == "orientation") {
    root_.orientation = vector3(tokens, 1, "root orientation");
  }
}

void AsfParser::bonedata_line(const std::vector<std::string_view>& tokens) {
  const std::string_view key = tokens[0];
  if (key == "begin") {
    if (open_bone_) {
      fail(line_,
           "'begin' inside the bone begun at line " + std::to_string(open_bone_->line) + "; expected 'end' first");
    }
    open_bone_.emplace();
    open_bone_->line = line_;
    return;
  }
  if (!open_bone_) fail(line_, quoted(key) + " outside a bone; expected 'begin'");
  BoneSpec& bone = *open_bone_;
  if (key == "end") {
    finish_bone();
  } else if (key == "name") {
    if (tokens.size() != 2) fail(line_, "bone 'name' needs one word; expected 'name lfemur'");
    bone.name = std::string(tokens[1]);
    bone.name_line = line_;
  } else if (key == "direction") {
    bone.direction = vector3(tokens, 1, "bone direction");
    if (bone.direction->norm() == 0.0) fail(line_, "bone direction is zero; expected a non-zero vector");
  } else if (key == "length") {
    if (tokens.size() != 2) fail(line_, "bone 'length' needs one value");
    const double length = number(tokens[1], "bone length");
    if (length < 0.0) fail(line_, "bone length = " + std::string(tokens[1]) + "; violated: length >= 0");
    bone.length = length;
  } else if (key == "axis") {
    if (tokens.size() != 5) fail(line_, "bone 'axis' needs three angles and an order; expected e.g. 'axis 0 0 20 XYZ'");
    bone.axis_angles = vector3(tokens, 1, "bone axis");
    const std::optional<std::string> order = parse_axis_order(tokens[4]);
    if (!order) fail(line_, "bone axis order " + quoted(tokens[4]) + "; expected a permutation of XYZ");
    bone.axis_order = *order;
  } else if (key == "dof") {
    bone.dofs.clear();
    for (std::size_t i = 1; i < tokens.size(); ++i) {
      const std::optional<ChannelType> dof = parse_dof(tokens[i], /*allow_translation=*/false);
      if (!dof) {
        fail(line_, "bone dof " + quoted(tokens[i]) +
                        " is not supported; expected rx, ry, rz (bone translations and 'l' are not read)");
      }
      for (ChannelType seen : bone.dofs) {
        if (seen == *dof) fail(line_, "bone dof " + quoted(tokens[i]) + " listed twice; expected each once");
      }
      bone.dofs.push_back(*dof);
    }
  }
  // id, limits (and their continuation lines), bodymass, cofmass...: not used; ignored.
}

void AsfParser::finish_bone() {
  BoneSpec bone = std::move(*open_bone_);
  open_bone_.reset();
  auto missing = [&](std::string_view what) {
    fail(line_, "bone begun at line " + std::to_string(bone.line) + " has no '" + std::string(what) +
                    "'; expected name, direction, length and axis");
  };
  if (bone.name.empty()) missing("name");
  if (!bone.direction) missing("direction");
  if (!bone.length) missing("length");
  if (!bone.axis_angles) missing("axis");
  if (bone.name == kRootName) fail(bone.name_line, "a bone is named 'root'; expected that name for the root only");
  const auto [it, inserted] = bone_index_.emplace(bone.name, bones_.size());
  if (!inserted) {
    fail(bone.name_line, "duplicate bone name " + quoted(bone.name) + " (first at line " +
                             std::to_string(bones_[it->second].name_line) + "); expected unique names");
  }
  bones_.push_back(std::move(bone));
}

void AsfParser::hierarchy_line(const std::vector<std::string_view>& tokens) {
  if (tokens.size() == 1 && tokens[0] == "begin") {
    if (in_hierarchy_block_ || hierarchy_closed_) fail(line_, "second 'begin' in :hierarchy; expected one block");
    in_hierarchy_block_ = true;
    hierarchy_begin_line_ = line_;
    return;
  }
  if (tokens.size() == 1 && tokens[0] == "end") {
    if (!in_hierarchy_block_) fail(line_, "'end' in :hierarchy without 'begin'");
    in_hierarchy_block_ = false;
    hierarchy_closed_ = true;
    return;
  }
  if (!in_hierarchy_block_) fail(line_, quoted(tokens[0]) + " in :hierarchy outside begin/end; expected 'begin'");
  HierarchyLine entry;
  entry.line = line_;
  for (std::string_view token : tokens) entry.names.emplace_back(token);
  hierarchy_.push_back(std::move(entry));
}

Skeleton AsfParser::parse() {
  internal::TextLine line;
  while (reader_.next(line)) {
    line_ = line.number;
    const std::vector<std::string_view> tokens = internal::split_tokens(line.text);
    if (tokens.empty()) continue;
    if (tokens[0][0] == ':') {
      start_section(tokens[0]);
      continue;
    }
    switch (section_) {
      case Section::none:
        fail(line_, quoted(tokens[0]) + " before any section; expected a ':' keyword such as :version");
      case Section::ignored:
        break;
      case Section::units:
        units_line(tokens);
        break;
      case Section::root:
        root_line(tokens);
        break;
      case Section::bonedata:
        bonedata_line(tokens);
        break;
      case Section::hierarchy:
        hierarchy_line(tokens);
        break;
    }
  }
  line_ = reader_.line_number();
  if (open_bone_) {
    fail(line_, "file ends inside the bone begun at line " + std::to_string(open_bone_->line) + "; expected 'end'");
  }
  if (in_hierarchy_block_) {
    fail(line_, "file ends inside the :hierarchy block begun at line " + std::to_string(hierarchy_begin_line_) +
                    "; expected 'end'");
  }
  for (const auto& [seen, name] : {std::pair{seen_root_, ":root"}, std::pair{seen_bonedata_, ":bonedata"},
                                   std::pair{seen_hierarchy_, ":hierarchy"}}) {
    if (!seen) fail(0, std::string("no ") + name + " section; expected :root, :bonedata and :hierarchy");
  }
  if (!root_.has_order) fail(root_.line, ":root has no 'order'; expected e.g. 'order TX TY TZ RX RY RZ'");
  return build();
}

/// C = R_last * ... * R_first for the axes in `order`, angles (degrees) indexed by axis.
Eigen::Matrix3d compose_axis(const Eigen::Vector3d& degrees, const std::string& order) {
  Eigen::Matrix3d c = Eigen::Matrix3d::Identity();
  for (char letter : order) {
    const int axis = letter - 'X';
    const double radians = degrees[axis] * std::numbers::pi / 180.0;
    c = Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)).toRotationMatrix() * c;
  }
  return c;
}

Skeleton AsfParser::build() const {
  const std::size_t n = bones_.size();
  const std::size_t root = n;  // node index of the root in the tree below
  auto node_of = [&](const std::string& name) -> std::optional<std::size_t> {
    if (name == kRootName) return root;
    const auto it = bone_index_.find(name);
    if (it == bone_index_.end()) return std::nullopt;
    return it->second;
  };

  std::vector<std::vector<std::size_t>> children(n + 1);
  std::vector<long> parent_line(n, 0);
  std::vector<std::size_t> parent(n, root);
  for (const HierarchyLine& entry : hierarchy_) {
    const std::optional<std::size_t> p = node_of(entry.names[0]);
    if (!p) {
      fail(entry.line,
           "unknown bone " + quoted(entry.names[0]) + " in :hierarchy; expected 'root' or a bone from :bonedata");
    }
    for (std::size_t i = 1; i < entry.names.size(); ++i) {
      const std::optional<std::size_t> c = node_of(entry.names[i]);
      if (!c) {
        fail(entry.line, "unknown bone " + quoted(entry.names[i]) + " in :hierarchy; expected a bone from :bonedata");
      }
      if (*c == root) fail(entry.line, "'root' listed as a child; expected it only as a parent");
      if (parent_line[*c] != 0) {
        fail(entry.line, "bone " + quoted(entry.names[i]) + " has a second parent " + quoted(entry.names[0]) +
                             " (first at line " + std::to_string(parent_line[*c]) + "); expected one parent per bone");
      }
      parent_line[*c] = entry.line;
      parent[*c] = *p;
      children[*p].push_back(*c);
    }
  }

  // Depth-first, children in :hierarchy order; iterative so deep chains cannot overflow.
  std::vector<std::size_t> order;
  order.reserve(n + 1);
  std::vector<std::size_t> stack = {root};
  while (!stack.empty()) {
    const std::size_t node = stack.back();
    stack.pop_back();
    order.push_back(node);
    for (auto it = children[node].rbegin(); it != children[node].rend(); ++it) stack.push_back(*it);
  }
  if (order.size() != n + 1) {
    std::vector<bool> reached(n + 1, false);
    for (std::size_t node : order) reached[node] = true;
    for (std::size_t b = 0; b < n; ++b) {
      if (reached[b]) continue;
      if (parent_line[b] == 0) {
        fail(bones_[b].name_line, "bone " + quoted(bones_[b].name) +
                                      " is not in :hierarchy; expected it as a child of root or another bone");
      }
      fail(parent_line[b],
           "hierarchy cycle through bone " + quoted(bones_[b].name) + "; expected a tree rooted at 'root'");
    }
  }

  const double to_degrees = radians_ ? 180.0 / std::numbers::pi : 1.0;
  Skeleton skeleton;
  skeleton.metres_per_unit = 0.0254 / length_unit_;
  skeleton.joints.reserve(n + 1);
  std::vector<int> joint_of(n + 1, -1);
  int column = 0;
  for (std::size_t node : order) {
    Joint joint;
    std::span<const ChannelType> dofs;
    if (node == root) {
      joint.name = std::string(kRootName);
      joint.parent = -1;
      joint.offset = root_.position;
      joint.axis = compose_axis(root_.orientation * to_degrees, root_.axis_order);
      dofs = root_.order;
    } else {
      const BoneSpec& bone = bones_[node];
      joint.name = bone.name;
      joint.parent = joint_of[parent[node]];
      // The joint sits at the bone's start: the parent bone's tip (the root position for
      // children of the root). At rest every G is identity, so world vectors are local.
      if (parent[node] != root) {
        const BoneSpec& up = bones_[parent[node]];
        joint.offset = up.direction->normalized() * *up.length;
      }
      joint.axis = compose_axis(*bone.axis_angles * to_degrees, bone.axis_order);
      if (children[node].empty()) joint.end_site = bone.direction->normalized() * *bone.length;
      dofs = bone.dofs;
    }
    joint.channels = internal::channels_from_dofs(dofs);
    joint.first_channel = column;
    column += static_cast<int>(joint.channels.size());
    joint_of[node] = skeleton.joint_count();
    skeleton.joints.push_back(std::move(joint));
  }
  skeleton.validate();
  return skeleton;
}

// ---------------------------------------------------------------------------------------
// AMC: the hot path. One pass over the bytes, no per-line allocation.

// Byte classes: 0 other, 1 blank, 2 line end.
constexpr std::array<unsigned char, 256> make_classes() {
  std::array<unsigned char, 256> classes{};
  for (int c = 0; c < 256; ++c) {
    if (internal::is_blank(static_cast<char>(c))) classes[c] = 1;
    if (internal::is_line_end(static_cast<char>(c))) classes[c] = 2;
  }
  return classes;
}
constexpr std::array<unsigned char, 256> kClasses = make_classes();

class AmcParser {
 public:
  AmcParser(std::string_view text, const Skeleton& skeleton, const std::string& source)
      : skeleton_(skeleton), source_(source) {
    text = internal::strip_utf8_bom(text);
    begin_ = p_ = text.data();
    end_ = text.data() + text.size();
    const int n_joints = skeleton.joint_count();
    slots_.resize(n_joints);
    for (int j = 0; j < n_joints; ++j) {
      const Joint& joint = skeleton.joints[j];
      slots_[j] = internal::dof_slots(joint.channels);
      for (int& slot : slots_[j]) slot += joint.first_channel;
      by_name_.emplace(joint.name, j);
      if (!joint.channels.empty()) ++required_;
    }
    seen_frame_.assign(n_joints, -1);
    seen_line_.assign(n_joints, 0);
    n_channels_ = skeleton.channel_count();
  }

  Motion parse(double fps);

 private:
  [[noreturn]] void fail(long line, const std::string& message) const { throw ParseError(source_, line, message); }
  unsigned char cls(const char* q) const { return kClasses[static_cast<unsigned char>(*q)]; }
  bool at_line_end() const { return p_ == end_ || cls(p_) == 2; }
  void skip_blanks() {
    while (p_ != end_ && cls(p_) == 1) ++p_;
  }
  /// Moves past the rest of the line and its terminator.
  void next_line() {
    while (p_ != end_ && cls(p_) != 2) ++p_;
    if (p_ == end_) return;
    p_ += (*p_ == '\r' && p_ + 1 != end_ && p_[1] == '\n') ? 2 : 1;
    ++line_;
  }
  std::string_view token_at(const char* q) const {
    const char* e = q;
    while (e != end_ && cls(e) == 0) ++e;
    return {q, static_cast<std::size_t>(e - q)};
  }
  /// True when only blanks or a comment remain on the line.
  bool rest_is_empty() {
    skip_blanks();
    return at_line_end() || *p_ == '#';
  }
  /// The last line of the text (a final terminator does not start another line).
  long last_line() const { return (begin_ != end_ && internal::is_line_end(end_[-1])) ? line_ - 1 : line_; }
  void frame_line();
  void bone_line(std::string_view name);
  void close_frame(bool at_end);
  int find_joint(std::string_view name);

  const Skeleton& skeleton_;
  const std::string& source_;
  const char* begin_ = nullptr;
  const char* p_ = nullptr;
  const char* end_ = nullptr;
  long line_ = 1;
  int n_channels_ = 0;
  int required_ = 0;
  std::vector<std::vector<int>> slots_;  // per joint: AMC value position -> frame column
  std::unordered_map<std::string_view, int> by_name_;
  std::vector<int> seen_frame_;
  std::vector<long> seen_line_;
  int seen_required_ = 0;
  bool radians_ = false;

  long frames_ = 0;  // frames started
  long last_number_ = 0;
  long frame_line_ = 0;
  std::vector<float> values_;
  // Bone lines usually come in the same order every frame: predict from the last one.
  std::vector<int> previous_order_, current_order_;
  const char* frame_start_ = nullptr;
};

int AmcParser::find_joint(std::string_view name) {
  const std::size_t k = current_order_.size();
  if (k < previous_order_.size()) {
    const int guess = previous_order_[k];
    if (skeleton_.joints[guess].name == name) return guess;
  }
  const auto it = by_name_.find(name);
  return it == by_name_.end() ? -1 : it->second;
}

void AmcParser::close_frame(bool at_end) {
  if (seen_required_ == required_) return;
  const long frame = frames_ - 1;
  for (int j = 0; j < skeleton_.joint_count(); ++j) {
    if (skeleton_.joints[j].channels.empty() || seen_frame_[j] == frame) continue;
    const std::string where = "frame " + std::to_string(last_number_) + " (line " + std::to_string(frame_line_) + ")";
    fail(at_end ? last_line() : line_, (at_end ? "file ends inside " + where + ", which" : where) +
                                           " has no line for bone " + quoted(skeleton_.joints[j].name) +
                                           "; expected a line for every bone with dofs" +
                                           (at_end ? " (truncated file?)" : ""));
  }
}

void AmcParser::frame_line() {
  long number = 0;
  const auto [ptr, ec] = std::from_chars(p_, end_, number);
  if (ec != std::errc() || (ptr != end_ && cls(ptr) == 0 && *ptr != '#')) {
    fail(line_, "frame number " + quoted(token_at(p_)) + " is not an integer; expected a frame number or a bone line");
  }
  p_ = ptr;
  if (!rest_is_empty()) {
    fail(line_, "text " + quoted(token_at(p_)) + " after frame number " + std::to_string(number) +
                    "; expected the frame number alone on its line");
  }
  if (frames_ > 0) {
    close_frame(false);
    if (number != last_number_ + 1) {
      fail(line_, "frame number " + std::to_string(number) + " after " + std::to_string(last_number_) + "; expected " +
                      std::to_string(last_number_ + 1) + " (frames must be consecutive)");
    }
    if (frames_ == 1) {
      // Reserve for the whole file from the first frame's size: bounded by the real bytes.
      const std::size_t frame_bytes = std::max<std::size_t>(1, static_cast<std::size_t>(p_ - frame_start_));
      const std::size_t estimate = static_cast<std::size_t>(end_ - p_) / frame_bytes + 2;
      values_.reserve(estimate * static_cast<std::size_t>(n_channels_));
    }
  } else {
    frame_start_ = p_;
  }
  last_number_ = number;
  frame_line_ = line_;
  ++frames_;
  values_.resize(values_.size() + static_cast<std::size_t>(n_channels_), 0.0f);
  seen_required_ = 0;
  previous_order_.swap(current_order_);
  current_order_.clear();
}

void AmcParser::bone_line(std::string_view name) {
  if (frames_ == 0) {
    fail(line_, "bone line " + quoted(name) + " before the first frame number; expected a frame number");
  }
  const int j = find_joint(name);
  if (j < 0) fail(line_, "unknown bone " + quoted(name) + "; expected a bone of the ASF skeleton");
  const long frame = frames_ - 1;
  if (seen_frame_[j] == frame) {
    fail(line_, "bone " + quoted(name) + " appears twice in frame " + std::to_string(last_number_) +
                    " (first at line " + std::to_string(seen_line_[j]) + "); expected one line per bone");
  }
  seen_frame_[j] = frame;
  seen_line_[j] = line_;
  current_order_.push_back(j);
  const std::vector<int>& slots = slots_[j];
  if (!slots.empty()) ++seen_required_;
  float* row = values_.data() + values_.size() - static_cast<std::size_t>(n_channels_);
  std::size_t count = 0;
  for (;;) {
    skip_blanks();
    if (at_line_end() || *p_ == '#') break;
    const char* start = p_;
    if (*p_ == '+' && p_ + 1 != end_ && p_[1] != '-' && p_[1] != '+') ++p_;
    float value = 0.0f;
    auto [ptr, ec] = std::from_chars(p_, end_, value);
    if (ec == std::errc::result_out_of_range) {
      // Underflow (|x| < FLT_MIN, e.g. 1e-50) is a legitimate near-zero angle.
      double wide = 0.0;
      const auto [wide_ptr, wide_ec] = std::from_chars(p_, end_, wide);
      if (wide_ec == std::errc() && std::fabs(wide) < FLT_MIN) {
        value = static_cast<float>(wide);
        ptr = wide_ptr;
        ec = std::errc();
      }
    }
    if (ec != std::errc() || (ptr != end_ && cls(ptr) == 0 && *ptr != '#')) {
      const NumberStatus status =
          ec == std::errc::result_out_of_range ? NumberStatus::out_of_range : NumberStatus::not_a_number;
      fail(line_, "value " + quoted(token_at(start)) + " of bone " + quoted(name) + " " +
                      std::string(internal::describe(status)) + "; expected a finite number");
    }
    if (!std::isfinite(value)) {
      fail(line_, "value " + quoted(token_at(start)) + " of bone " + quoted(name) +
                      " is not finite (NaN or Inf); expected a finite number");
    }
    if (count < slots.size()) row[slots[count]] = value;
    ++count;
    p_ = ptr;
  }
  if (count != slots.size()) {
    fail(line_, "bone " + quoted(name) + " has " + std::to_string(count) + " values; expected " +
                    std::to_string(slots.size()) + " (its ASF dof list)");
  }
}

Motion AmcParser::parse(double fps) {
  while (p_ != end_) {
    skip_blanks();
    if (at_line_end() || *p_ == '#') {
      next_line();
      continue;
    }
    const char c = *p_;
    if (c == ':') {
      const std::string_view keyword = token_at(p_);
      if (frames_ > 0) fail(line_, "keyword " + quoted(keyword) + " after the first frame; expected it in the header");
      if (equals_ignoring_case(keyword, ":RADIANS")) radians_ = true;
      if (equals_ignoring_case(keyword, ":DEGREES")) radians_ = false;
      // :FULLY-SPECIFIED and other header flags change nothing here.
      next_line();
      continue;
    }
    if (c >= '0' && c <= '9') {
      frame_line();
    } else {
      const std::string_view name = token_at(p_);
      p_ += name.size();
      bone_line(name);
    }
    next_line();
  }
  if (frames_ == 0) fail(last_line(), "no frames; expected a frame number followed by one line per bone");
  close_frame(true);

  Motion motion;
  motion.skeleton = skeleton_;
  motion.frame_time_s = 1.0 / fps;
  motion.frames = Eigen::Map<const FrameMatrix>(values_.data(), frames_, n_channels_);
  if (radians_) {
    const float to_degrees = static_cast<float>(180.0 / std::numbers::pi);
    for (const Joint& joint : skeleton_.joints) {
      for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        if (is_rotation(joint.channels[c])) motion.frames.col(joint.first_channel + static_cast<int>(c)) *= to_degrees;
      }
    }
  }
  return motion;
}

}  // namespace

Skeleton parse_asf(std::string_view text, const std::string& source_name) {
  return AsfParser(text, source_name).parse();
}

Skeleton read_asf(const std::string& path) { return parse_asf(read_file_bytes(path), path); }

Motion parse_amc(std::string_view text, const Skeleton& skeleton, double fps, const std::string& source_name) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw std::invalid_argument("parse_amc: fps = " + std::to_string(fps) + "; violated: fps > 0");
  }
  return AmcParser(text, skeleton, source_name).parse(fps);
}

Motion read_amc(const std::string& path, const Skeleton& skeleton, double fps) {
  return parse_amc(read_file_bytes(path), skeleton, fps, path);
}

}  // namespace mv::io
