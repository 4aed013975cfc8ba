#include "io/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <functional>
#include <iostream>
#include <iterator>
#include <sstream>

#include "io/config/config_schema.hpp"
#include "io/config/field_reader.hpp"
#include "io/motion/motion_file.hpp"

namespace mv::io {

namespace {

// Reads fields through a FieldReader; validates each struct as soon as it is read.
class ReadVisitor {
 public:
  explicit ReadVisitor(FieldReader& reader) : reader_(reader) {}

  template <class T>
  void field(const char* key, T& value, const char*) {
    reader_.read(key, value);
  }

  template <class E>
  void choice(const char* key, E& value, const schema::Choices<E>& choices, const char*) {
    std::string text;
    reader_.read(key, text);
    if (text.empty()) return;
    std::string allowed;
    for (const auto& [name, option] : choices) {
      if (text == name) {
        value = option;
        return;
      }
      allowed += (allowed.empty() ? "" : ", ") + std::string(name);
    }
    reader_.fail(key, "expected one of " + allowed + ", found '" + text + "'");
  }

  void section(const char* key, const char*, const std::function<void(ReadVisitor&)>& body) {
    FieldReader child = reader_.child(key);
    ReadVisitor sub(child);
    body(sub);
    child.finish();
  }

  void validate(const std::string& message) { reader_.check(message); }

 private:
  FieldReader& reader_;
};

// Writes fields as YAML, with comments when documenting.
class WriteVisitor {
 public:
  WriteVisitor(YAML::Emitter& out, bool comments) : out_(out), comments_(comments) {}

  template <class T>
  void field(const char* key, const T& value, const char* doc) {
    out_ << YAML::Key << key << YAML::Value;
    write(value);
    if (comments_) out_ << YAML::Comment(doc);
  }

  template <class E>
  void choice(const char* key, const E& value, const schema::Choices<E>& choices, const char* doc) {
    for (const auto& [name, option] : choices) {
      if (option == value) field(key, std::string(name), doc);
    }
  }

  void section(const char* key, const char* doc, const std::function<void(WriteVisitor&)>& body) {
    if (comments_) out_ << YAML::Newline << YAML::Comment(doc);
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    body(*this);
    out_ << YAML::EndMap;
  }

  void validate(const std::string&) {}

 private:
  template <class T>
  void write(const T& value) {
    if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      out_ << YAML::Flow << YAML::BeginSeq;
      for (const std::string& item : value) out_ << item;
      out_ << YAML::EndSeq;
    } else if constexpr (std::is_same_v<T, std::string>) {
      out_ << YAML::DoubleQuoted << value;
    } else if constexpr (std::is_same_v<T, bool>) {
      out_ << (value ? "true" : "false");
    } else if constexpr (std::is_floating_point_v<T>) {
      char text[32];  // the shortest text that reads back as the same double
      const auto [end, ec] = std::to_chars(text, text + sizeof text, value);
      out_ << std::string(text, ec == std::errc() ? end : text);
    } else {
      out_ << value;
    }
  }

  YAML::Emitter& out_;
  bool comments_;
};

void apply_override(YAML::Node& root, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + assignment + ": the value is not valid YAML: " + e.msg);
  }
  // Walk the path with fresh handles: yaml-cpp node assignment rebinds, so keep parents.
  std::vector<std::string> keys;
  for (std::size_t start = 0; start <= path.size();) {
    const std::size_t dot = std::min(path.find('.', start), path.size());
    keys.push_back(path.substr(start, dot - start));
    start = dot + 1;
  }
  std::function<void(YAML::Node, std::size_t)> set = [&](YAML::Node node, std::size_t i) {
    if (i + 1 == keys.size()) {
      node[keys[i]] = value;
      return;
    }
    if (!node[keys[i]] || !node[keys[i]].IsMap()) node[keys[i]] = YAML::Node(YAML::NodeType::Map);
    set(node[keys[i]], i + 1);
  };
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  set(root, 0);
}

// yaml-cpp writes a comment before a nested key at column 0: indent each comment line
// like the line it documents, and put a blank line before each top-level section.
std::string indent_comments(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string line = lines[i];
    if (line.empty()) continue;
    if (line.rfind("# ", 0) == 0 && i + 1 < lines.size()) {
      const std::string& next = lines[i + 1];
      const std::size_t indent = next.find_first_not_of(' ');
      if (indent == 0 && i > 0) out += "\n";
      if (indent != std::string::npos) line = std::string(indent, ' ') + line;
    }
    out += line + "\n";
  }
  return out;
}

std::string emit(Config& config, bool comments) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  WriteVisitor writer(out, comments);
  schema::visit(writer, config);
  out << YAML::EndMap;
  return indent_comments(out.c_str());
}

}  // namespace

Config parse_config(const std::string& yaml_text, const std::string& source,
                    const std::vector<std::string>& overrides) {
  YAML::Node root = parse_yaml(yaml_text, source);
  // A top level that is not a map is the reader's ConfigError; give it before a --set
  // indexes into it (yaml-cpp throws BadSubscript indexing a scalar).
  if (!overrides.empty()) (void)FieldReader(root, "", source);
  for (const std::string& o : overrides) apply_override(root, o);
  Config config;
  FieldReader top(root, "", source);
  ReadVisitor reader(top);
  schema::visit(reader, config);
  top.finish();
  return config;
}

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::string text;
  try {
    text = path == "-" ? std::string(std::istreambuf_iterator<char>(std::cin), {}) : read_file_bytes(path);
  } catch (const std::exception& e) {
    throw ConfigError(std::string(e.what()));
  }
  return parse_config(text, path == "-" ? "standard input" : path, overrides);
}

std::string default_config_yaml() {
  Config defaults;
  return "# motionvocab configuration: every key with its default (motionvocab config --print-defaults).\n" +
         emit(defaults, true);
}

void GlobalConfig::apply(VocabularyOptions& options) const {
  for (StIsomapOptions* o : {&options.primitive_embedding, &options.behavior_embedding, &options.regimes.embedding}) {
    o->geodesic_method = method;
    o->exact_max_points = exact_max_points;
    o->blockwise_max_points = blockwise_max_points;
    o->geodesic_block = block_rows;
    o->landmark.landmarks = landmarks;
    o->landmark.seed = landmark_seed;
  }
}

std::string GlobalConfig::Validate() const {
  if (exact_max_points < 0)
    return "exact_max_points = " + std::to_string(exact_max_points) + "; violated: exact_max_points >= 0";
  if (blockwise_max_points < exact_max_points) {
    return "blockwise_max_points = " + std::to_string(blockwise_max_points) +
           "; violated: blockwise_max_points >= exact_max_points";
  }
  if (block_rows < 1) return "block_rows = " + std::to_string(block_rows) + "; violated: block_rows >= 1";
  if (landmarks < 3) return "landmarks = " + std::to_string(landmarks) + "; violated: landmarks >= 3";
  return "";
}

std::string config_yaml(const Config& config) {
  Config copy = config;
  return emit(copy, false);
}

std::string stage_parameters_yaml(const Config& config, const std::string& stage) {
  Config copy = config;
  YAML::Emitter out;
  out << YAML::BeginMap;
  WriteVisitor writer(out, false);
  if (stage == "segment")
    writer.section("segment", "", [&](WriteVisitor& s) { schema::visit(s, copy.segment); });
  else if (stage == "derive")
    writer.section("derive", "", [&](WriteVisitor& s) { schema::visit(s, copy.derive); });
  else if (stage == "synth")
    writer.section("synth", "", [&](WriteVisitor& s) { schema::visit(s, copy.synth); });
  else if (stage == "global") {
    copy.global.enabled = false;  // whether `run` derives it, not how: not in the stamp
    writer.section("derive", "", [&](WriteVisitor& s) { schema::visit(s, copy.derive); });
    writer.section("global", "", [&](WriteVisitor& s) { schema::visit(s, copy.global); });
  } else
    throw std::invalid_argument("stage_parameters_yaml: unknown stage '" + stage + "'");
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace mv::io
