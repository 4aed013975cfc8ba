#include "io/config/field_reader.hpp"

#include <charconv>
#include <cmath>

namespace mv::io {

namespace {

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined value";
  }
}

}  // namespace

YAML::Node parse_yaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
}

FieldReader::FieldReader(YAML::Node node, std::string path, std::string source)
    : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(source_ + ": key " + (path_.empty() ? std::string("<top>") : path_) +
                      ": expected a map of keys, found " + describe(node_));
  }
}

std::string FieldReader::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void FieldReader::fail(const std::string& key, const std::string& message) const {
  throw ConfigError(source_ + ": key " + key_path(key) + ": " + message);
}

void FieldReader::check(const std::string& validation_message) const {
  if (validation_message.empty()) return;
  // The message starts with the field name (possibly dotted): "field = value; violated: ...".
  const std::size_t space = validation_message.find(' ');
  const std::string field = validation_message.substr(0, space);
  throw ConfigError(source_ + ": key " + key_path(field) + ": invalid value: " + validation_message);
}

bool FieldReader::has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }

YAML::Node FieldReader::scalar(const std::string& key, const char* expected) {
  known_.insert(key);
  YAML::Node value = node_[key];
  if (!value.IsScalar()) fail(key, std::string("expected ") + expected + ", found " + describe(value));
  return value;
}

void FieldReader::read(const std::string& key, double& value) {
  known_.insert(key);
  if (!has(key)) return;
  const std::string text = scalar(key, "a number").Scalar();
  double parsed = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(parsed)) {
    fail(key, "expected a finite number, found '" + text + "'");
  }
  value = parsed;
}

void FieldReader::read(const std::string& key, int& value) {
  known_.insert(key);
  if (!has(key)) return;
  const std::string text = scalar(key, "an integer").Scalar();
  int parsed = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (ec != std::errc() || end != text.data() + text.size()) fail(key, "expected an integer, found '" + text + "'");
  value = parsed;
}

void FieldReader::read(const std::string& key, std::uint64_t& value) {
  known_.insert(key);
  if (!has(key)) return;
  const std::string text = scalar(key, "a non-negative integer").Scalar();
  std::uint64_t parsed = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  if (ec != std::errc() || end != text.data() + text.size()) {
    fail(key, "expected a non-negative integer, found '" + text + "'");
  }
  value = parsed;
}

void FieldReader::read(const std::string& key, bool& value) {
  known_.insert(key);
  if (!has(key)) return;
  const std::string text = scalar(key, "true or false").Scalar();
  if (text == "true")
    value = true;
  else if (text == "false")
    value = false;
  else
    fail(key, "expected true or false, found '" + text + "'");
}

void FieldReader::read(const std::string& key, std::string& value) {
  known_.insert(key);
  if (!has(key)) return;
  value = scalar(key, "a string").Scalar();
}

void FieldReader::read(const std::string& key, std::vector<std::string>& value) {
  known_.insert(key);
  if (!has(key)) return;
  known_.insert(key);
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) fail(key, "expected a list of strings, found " + describe(list));
  value.clear();
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsScalar()) fail(key + "[" + std::to_string(i) + "]", "expected a string, found " + describe(list[i]));
    value.push_back(list[i].Scalar());
  }
}

void FieldReader::read(const std::string& key, std::vector<double>& value) {
  known_.insert(key);
  if (!has(key)) return;
  known_.insert(key);
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) fail(key, "expected a list of numbers, found " + describe(list));
  value.clear();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string text = list[i].IsScalar() ? list[i].Scalar() : std::string();
    double parsed = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
    if (!list[i].IsScalar() || ec != std::errc() || end != text.data() + text.size()) {
      fail(key + "[" + std::to_string(i) + "]", "expected a number, found " + describe(list[i]));
    }
    value.push_back(parsed);
  }
}

FieldReader FieldReader::child(const std::string& key) {
  known_.insert(key);
  return FieldReader(has(key) ? node_[key] : YAML::Node(YAML::NodeType::Map), key_path(key), source_);
}

std::vector<FieldReader> FieldReader::children(const std::string& key) {
  known_.insert(key);
  std::vector<FieldReader> out;
  if (!has(key)) return out;
  known_.insert(key);
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) fail(key, "expected a list, found " + describe(list));
  for (std::size_t i = 0; i < list.size(); ++i)
    out.emplace_back(list[i], key_path(key) + "[" + std::to_string(i) + "]", source_);
  return out;
}

void FieldReader::finish() const {
  if (!node_ || !node_.IsMap()) return;
  std::string known;
  for (const std::string& key : known_) known += (known.empty() ? "" : ", ") + key;
  for (const auto& entry : node_) {
    // A complex key (YAML's "? ", a list or a map) is not one of ours either;
    // as<std::string>() would throw yaml-cpp's BadConversion on it.
    const YAML::Node& k = entry.first;
    const std::string key = k.IsScalar() || k.IsNull() ? k.as<std::string>() : describe(k);
    if (!known_.count(key)) {
      fail(key, "unknown key" + (known.empty() ? std::string() : " (known keys here: " + known + ")"));
    }
  }
}

}  // namespace mv::io
