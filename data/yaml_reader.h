// Strict reading of YAML configuration files: every value is read through a Field that knows
// its dotted path ("controller.gains.Kd") and its place in the file, so that a bad value is
// reported as  "FILE:LINE:COL: controller.gains.Kd = [1, -2]; expected entries > 0"  and an
// unknown (misspelt) key is an error rather than silently ignored.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptune {

// Bad configuration input: the message names the file, line/column, field, value and rule.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Applies `--set key=value` overrides: `key` is a dotted path (list entries by index:
// "controller.gains.Kd.1"), `value` is parsed as YAML ("[10, 10]", "0.5", "pd"). Creates missing
// map entries. Throws ConfigError for a malformed override.
void ApplyOverride(YAML::Node root, const std::string& assignment);

// Limits checked once for every YAML document read (each file and each `--set` value), before any
// field is read; a document past one is refused with ConfigError naming the file, line and key.
// Also refused: a key given twice in one map, and a key that is not a plain name.
inline constexpr std::size_t kYamlMaxBytes = 16u << 20;  // file size, bytes
inline constexpr int kYamlMaxDepth = 64;                 // nesting of maps and lists
// Nodes after alias expansion: an alias counts all the nodes of its anchor at every use, so a
// "billion laughs" document is refused at this count instead of being walked.
inline constexpr std::size_t kYamlMaxNodes = 100000;

// A YAML node with its path, for strict typed reading.
class Field {
 public:
  // A missing node (yaml-cpp "zombie") is replaced by a null node carrying `fallback_mark` (its
  // parent's place in the file) for messages. `overridden`: the dotted KEYs of the `--set`
  // overrides applied to the document; messages about those values name the override instead of
  // a line.
  Field(const YAML::Node& node, std::string path, std::shared_ptr<const std::string> file,
        YAML::Mark fallback_mark = YAML::Mark::null_mark(),
        std::shared_ptr<const std::vector<std::string>> overridden = nullptr);

  const std::string& Path() const { return path_; }
  bool IsDefined() const { return !node_.IsNull(); }
  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  const YAML::Node& Node() const { return node_; }

  // Child by key (undefined child if absent); marks the key as known.
  Field operator[](const std::string& key) const;
  // Sequence entry.
  Field At(std::size_t index) const;
  std::size_t Size() const { return node_.size(); }
  // Map keys in file order.
  std::vector<std::string> Keys() const;

  double AsDouble() const;
  int AsInt() const;
  bool AsBool() const;
  std::string AsString() const;
  std::vector<double> AsDoubles() const;  // a sequence of numbers, or one number
  std::vector<std::string> AsStrings() const;

  double Double(const std::string& key, double fallback) const;
  int Int(const std::string& key, int fallback) const;
  bool Bool(const std::string& key, bool fallback) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  std::vector<double> Doubles(const std::string& key, const std::vector<double>& fallback) const;

  // Throws ConfigError "FILE:LINE:COL: PATH = VALUE; expected RULE".
  [[noreturn]] void Fail(const std::string& rule) const;
  // Throws ConfigError "FILE:LINE:COL: PATH: MESSAGE".
  [[noreturn]] void FailMessage(const std::string& message) const;
  // Throws for any key of this map not in `known` (typo protection), with the nearest known key
  // when it looks like a typo ("did you mean ...?") and the list of known keys, and for a defined
  // value that is not a map.
  void CheckKeys(const std::set<std::string>& known) const;
  // "FILE:LINE:COL", "FILE (--set KEY)" for a value given by an override, or "FILE".
  std::string Where() const;
  const std::string& File() const { return *file_; }  // the file (source) name
  std::string ValueText() const;

 private:
  YAML::Node node_;
  YAML::Mark mark_;
  std::string path_;
  std::shared_ptr<const std::string> file_;
  std::shared_ptr<const std::vector<std::string>> overridden_;
};

// Loads a YAML file (or a string when `text` is set), checks it against the limits above and
// applies overrides. Throws ConfigError naming the file and line for a YAML syntax error, a
// duplicate key or a limit, and naming the file and the cause when it cannot be read (missing, a
// folder, a symlink loop, too large).
Field LoadYamlFile(const std::string& path, const std::vector<std::string>& overrides);
Field LoadYamlText(const std::string& text, const std::string& source_name,
                   const std::vector<std::string>& overrides);

}  // namespace adaptune
