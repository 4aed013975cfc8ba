#pragma once
// Typed, path-aware reading of YAML maps. Every key read is remembered, so `finish()`
// can reject the keys nobody asked for; every error names the file, the key path, what
// was expected and what was found.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace mv::io {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FieldReader {
 public:
  /// `node` must be a map (or null, read as empty); `path` is its key path ("" for the top).
  FieldReader(YAML::Node node, std::string path, std::string source);

  /// Reads `key` into `value` when present; keeps the default otherwise.
  void read(const std::string& key, double& value);
  void read(const std::string& key, int& value);
  void read(const std::string& key, std::uint64_t& value);
  void read(const std::string& key, bool& value);
  void read(const std::string& key, std::string& value);
  void read(const std::string& key, std::vector<std::string>& value);
  void read(const std::string& key, std::vector<double>& value);

  /// True when `key` is present.
  bool has(const std::string& key) const;
  /// The map under `key` (an empty map when absent).
  FieldReader child(const std::string& key);
  /// The sequence under `key`, one reader per element map.
  std::vector<FieldReader> children(const std::string& key);

  /// Throws ConfigError naming every key present but never read.
  void finish() const;

  /// "file: key a.b.c: <message>".
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  /// Fails with a Ceres-style validation message ("field = value; violated: ...") whose
  /// field is a key below this map.
  void check(const std::string& validation_message) const;

  const std::string& path() const { return path_; }

 private:
  std::string key_path(const std::string& key) const;
  YAML::Node scalar(const std::string& key, const char* expected);

  YAML::Node node_;
  std::string path_;
  std::string source_;
  std::set<std::string> known_;
};

/// Parses YAML text, turning yaml-cpp's syntax errors into ConfigError with file:line.
YAML::Node parse_yaml(const std::string& text, const std::string& source);

}  // namespace mv::io
