// Strict reading of YAML: every key must be known, every value of the right type and range,
// and every error names the file, the line and the key path ("controller.pole").
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "passivearm/model/error.hpp"

namespace passivearm::experiments {

// A bad config: the message is "FILE:LINE: PATH: expected X, got Y".
class ConfigError : public InvalidInput {
 public:
  ConfigError(const std::string& path, const std::string& message) : InvalidInput(path, message) {}
};

// Line numbers of every key read, by path, so that errors found later (when core objects are
// built) can still point at the right line.
class SourceMap {
 public:
  explicit SourceMap(std::string file = "") : file_(std::move(file)) {}
  void Note(const std::string& path, int line) { lines_[path] = line; }
  bool Knows(const std::string& path) const { return lines_.count(path) > 0; }
  // The line of `path` or of its closest recorded ancestor; 0 if none.
  int LineOf(const std::string& path) const;
  const std::string& file() const { return file_; }
  // "FILE:LINE: " prefix for `path`.
  std::string Where(const std::string& path) const;
  [[noreturn]] void Fail(const std::string& path, const std::string& message) const;

 private:
  std::string file_;
  std::map<std::string, int> lines_;
};

// A map node being read. Get*() mark keys as known; Finish() rejects the rest.
class YamlMap {
 public:
  YamlMap(const YAML::Node& node, std::string path, SourceMap* source);

  bool Has(const std::string& key) const;
  YAML::Node Node(const std::string& key) const;  // the raw child (marks the key used)
  std::string PathOf(const std::string& key) const;

  double GetDouble(const std::string& key, double fallback);
  double RequireDouble(const std::string& key);
  int GetInt(const std::string& key, int fallback);
  std::uint64_t GetUint64(const std::string& key, std::uint64_t fallback);
  bool GetBool(const std::string& key, bool fallback);
  std::string GetString(const std::string& key, const std::string& fallback);
  std::string RequireString(const std::string& key);
  std::vector<double> GetDoubles(const std::string& key, const std::vector<double>& fallback);
  std::vector<std::string> GetStrings(const std::string& key,
                                      const std::vector<std::string>& fallback);
  // One of `choices`.
  std::string GetChoice(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices);
  // Sub-map (empty map if absent).
  YamlMap GetMap(const std::string& key);
  // Sequence of maps.
  std::vector<YamlMap> GetMapList(const std::string& key);

  // Throws for any key not read.
  void Finish() const;
  const std::string& path() const { return path_; }
  SourceMap* source() const { return source_; }
  int line() const { return line_; }

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

 private:
  YAML::Node node_;
  std::string path_;
  SourceMap* source_;
  int line_ = 0;
  mutable std::set<std::string> used_;
};

// Converts a scalar node to a double, naming `path` in the error.
double ScalarToDouble(const YAML::Node& node, const std::string& path, const SourceMap& source);

// Parses YAML text; syntax errors become ConfigError with the line.
YAML::Node ParseYaml(const std::string& text, const std::string& file);
YAML::Node LoadYamlFile(const std::string& file);

}  // namespace passivearm::experiments
