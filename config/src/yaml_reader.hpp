// Strict reading of YAML nodes for the config: yaml-cpp 0.7 takes the first of duplicate
// keys, reads 010 as 8 and yes/on as true, accepts .nan and reports 0-based lines, so every
// value goes through here (docs/design.md §5; docs/config.md, "Values"). Every error is an
// mpctune::Error of kind kInvalidInput about its key path, placed at its file and line.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mpctune/config/config.hpp"

namespace mpctune {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : source_(std::move(file)) {}
  /// A reader that starts from `source`'s lines and overrides (a schedule point's).
  explicit YamlReader(SourceMap source) : source_(std::move(source)) {}

  /// Parses exactly one YAML document from `text` (errors: syntax, empty, several documents).
  YAML::Node parse(const std::string& text);
  /// Puts `o`'s value at its key in `root` (a mapping), creating the mappings on the way.
  void apply(YAML::Node& root, const Override& o);

  /// `node` must be a mapping whose keys are unique plain strings from `allowed`; an unknown
  /// key gets a did-you-mean. Records the line of every key.
  void expect_mapping(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> allowed);

  /// Child `key` of a mapping already checked by expect_mapping (an invalid node if absent).
  static YAML::Node child(const YAML::Node& map, const char* key);
  static bool has(const YAML::Node& map, const char* key);

  /// A plain decimal number: no leading zeros (octal), no hex, no .nan/.inf, finite.
  double number(const YAML::Node& node, const std::string& path);
  /// A plain decimal integer within int range.
  int integer(const YAML::Node& node, const std::string& path);
  /// A plain decimal integer in [0, 2^32 - 1] (a seed).
  std::uint32_t uint32(const YAML::Node& node, const std::string& path);
  /// true or false, plain (not yes/no/on/off, which YAML 1.1 also reads as booleans).
  bool boolean(const YAML::Node& node, const std::string& path);
  /// A plain or quoted string scalar.
  std::string string(const YAML::Node& node, const std::string& path);
  /// A list of numbers (records the line of every element as path[i]).
  std::vector<double> number_list(const YAML::Node& node, const std::string& path);
  /// A sequence node (records the line of every element).
  void expect_sequence(const YAML::Node& node, const std::string& path);

  /// [[noreturn]] error at `node`'s line: "file:line: path: got value; expected expected".
  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& value,
                         const std::string& expected) const;
  /// The same error at the recorded line of `path` (or of its nearest recorded parent).
  [[noreturn]] void fail_at(const std::string& path, const std::string& value, const std::string& expected) const;

  /// 1-based line of a recorded key path, or its nearest recorded parent.
  int line_of(const std::string& path) const { return source_.line_of(path); }
  const std::string& file() const { return source_.file(); }
  const SourceMap& source() const { return source_; }

 private:
  std::string scalar_text(const YAML::Node& node, const std::string& path, const char* what);
  /// A plain decimal integer in [lowest, highest]; `what` is the expected text.
  long long whole(const YAML::Node& node, const std::string& path, const char* what, long long lowest,
                  long long highest);
  void record(const std::string& path, const YAML::Node& node);

  SourceMap source_;
};

/// Limits checked on the text before yaml-cpp parses it (docs/config.md): the size in bytes
/// (kMaxConfigBytes),
/// an upper bound on the nesting depth, the number of anchors and aliases, and the number of
/// keys and list entries.
inline constexpr int kMaxNestingDepth = 40;
inline constexpr int kMaxAnchorsAndAliases = 64;
/// 60 000 items: a schedule of 10 000 points with an inertia each holds about 40 000; yaml-cpp
/// takes about 7 us and 1.5 KB an item (0.4 s and 90 MB at the limit).
inline constexpr int kMaxYamlItems = 60000;

/// How a value reads in a message: the scalar itself, or "a list" / "a mapping" / "nothing".
std::string describe(const YAML::Node& node);

}  // namespace mpctune
