#include "data/yaml_reader.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

#include "data/suggest.h"

namespace adaptune {
namespace {

// "FILE:LINE:COL" (or "FILE" for a node without a place).
std::string At(const std::string& source, const YAML::Mark& mark) {
  std::ostringstream os;
  os << source;
  if (mark.line >= 0) os << ":" << mark.line + 1 << ":" << mark.column + 1;
  return os.str();
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// Walks a whole document once: nesting depth, expanded node count, duplicate and non-scalar keys.
class DocumentCheck {
 public:
  explicit DocumentCheck(std::string source) : source_(std::move(source)) {}

  void Walk(const YAML::Node& node, const std::string& path, int depth) {
    if (++nodes_ > kYamlMaxNodes) {
      throw ConfigError(At(source_, node.Mark()) + ": " + Name(path) +
                        ": the document expands to more than " + std::to_string(kYamlMaxNodes) +
                        " nodes (aliases count their anchor's nodes at every use); expected at "
                        "most " +
                        std::to_string(kYamlMaxNodes) + " (an alias bomb?)");
    }
    if (depth > kYamlMaxDepth) {
      throw ConfigError(At(source_, node.Mark()) + ": " + Name(path) + ": nested deeper than " +
                        std::to_string(kYamlMaxDepth) + " levels; expected at most " +
                        std::to_string(kYamlMaxDepth));
    }
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i)
        Walk(node[i], path + "[" + std::to_string(i) + "]", depth + 1);
    } else if (node.IsMap()) {
      std::map<std::string, YAML::Mark> seen;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) {
          throw ConfigError(At(source_, kv.first.Mark()) + ": " + Name(path) +
                            ": a key that is a list or map; expected a plain name");
        }
        const std::string& key = kv.first.Scalar();
        const auto [it, fresh] = seen.emplace(key, kv.first.Mark());
        if (!fresh) {
          throw ConfigError(At(source_, kv.first.Mark()) + ": duplicate key " + Join(path, key) +
                            " (first at " + At(source_, it->second) +
                            "); expected each key once in a map");
        }
        Walk(kv.second, Join(path, key), depth + 1);
      }
    }
  }

 private:
  static std::string Name(const std::string& path) {
    return path.empty() ? std::string("the top level") : path;
  }

  std::string source_;
  std::size_t nodes_ = 0;
};

// Parses YAML text and checks it as a whole; `source` names it in messages.
YAML::Node ParseChecked(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(At(source, e.mark) + ": YAML syntax error: " + e.msg);
  }
  DocumentCheck(source).Walk(root, "", 0);
  return root;
}

}  // namespace

void ApplyOverride(YAML::Node root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + assignment +
                      "': expected KEY=VALUE, e.g. controller.gains.beta=0.7");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + key + ": value '" + value + "' is not valid YAML: " + e.msg);
  }
  DocumentCheck("--set " + key).Walk(parsed, key, 0);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError("--set '" + assignment + "': empty path component");
    parts.push_back(part);
  }
  // Walk with fresh Node handles: yaml-cpp assignment to a handle rebinds it, so go through
  // a stack of nodes.
  std::vector<YAML::Node> stack{root};
  // yaml-cpp throws on operator[] of a scalar: report it as bad input instead.
  auto require_container = [&](const YAML::Node& node, std::size_t depth) {
    if (node.IsScalar()) {
      std::string prefix;
      for (std::size_t j = 0; j < depth; ++j) prefix += (j ? "." : "") + parts[j];
      throw ConfigError("--set " + key + ": " + prefix + " is a value ('" + node.Scalar() +
                        "'), not a map or list");
    }
  };
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = stack.back();
    const std::string& p = parts[i];
    require_container(cur, i);
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(p);
      } catch (...) {
        throw ConfigError("--set " + key + ": '" + p + "' is not a list index");
      }
      if (idx >= cur.size())
        throw ConfigError("--set " + key + ": index " + p + " out of range (size " +
                          std::to_string(cur.size()) + ")");
      stack.push_back(cur[idx]);
    } else {
      if (!cur[p] || cur[p].IsNull()) cur[p] = YAML::Node(YAML::NodeType::Map);
      stack.push_back(cur[p]);
    }
  }
  YAML::Node parent = stack.back();
  const std::string& last = parts.back();
  require_container(parent, parts.size() - 1);
  if (parent.IsSequence()) {
    std::size_t idx = 0;
    try {
      idx = std::stoul(last);
    } catch (...) {
      throw ConfigError("--set " + key + ": '" + last + "' is not a list index");
    }
    if (idx >= parent.size())
      throw ConfigError("--set " + key + ": index " + last + " out of range (size " +
                        std::to_string(parent.size()) + ")");
    parent[idx] = parsed;
  } else {
    parent[last] = parsed;
  }
}

Field::Field(const YAML::Node& node, std::string path, std::shared_ptr<const std::string> file,
             YAML::Mark fallback_mark, std::shared_ptr<const std::vector<std::string>> overridden)
    : path_(std::move(path)), file_(std::move(file)), overridden_(std::move(overridden)) {
  if (node.IsDefined() && !node.IsNull()) {
    node_ = node;
    mark_ = node.Mark();
  } else {
    mark_ = fallback_mark;
  }
  if (!file_) file_ = std::make_shared<const std::string>("<config>");
}

Field Field::operator[](const std::string& key) const {
  const std::string path = path_.empty() ? key : path_ + "." + key;
  if (!node_.IsMap()) return Field(YAML::Node(), path, file_, mark_, overridden_);
  const YAML::Node& self = node_;
  return Field(self[key], path, file_, mark_, overridden_);
}

Field Field::At(std::size_t index) const {
  const std::string path = path_ + "[" + std::to_string(index) + "]";
  if (!node_.IsSequence() || index >= node_.size())
    return Field(YAML::Node(), path, file_, mark_, overridden_);
  const YAML::Node& self = node_;
  return Field(self[index], path, file_, mark_, overridden_);
}

std::vector<std::string> Field::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

std::string Field::Where() const {
  std::ostringstream os;
  os << *file_;
  // A value that came from `--set KEY=VALUE` has no place in the file (yaml-cpp marks it 1:1):
  // name the override instead. "a.b[1]" is spelt "a.b.1" on the command line.
  if (overridden_) {
    std::string dotted;
    for (char ch : path_) {
      if (ch != ']') dotted += ch == '[' ? '.' : ch;
    }
    for (auto it = overridden_->rbegin(); it != overridden_->rend(); ++it) {
      const std::string& k = *it;
      const bool at_or_below = dotted == k || dotted.rfind(k + ".", 0) == 0;
      const bool created_above = mark_.line < 0 && k.rfind(dotted + ".", 0) == 0;
      if (at_or_below || created_above) {
        os << " (--set " << k << ")";
        return os.str();
      }
    }
  }
  const YAML::Mark& m = mark_;
  if (m.line >= 0) os << ":" << m.line + 1 << ":" << m.column + 1;
  return os.str();
}

std::string Field::ValueText() const {
  if (node_.IsNull()) return "(missing)";
  if (node_.IsScalar()) return node_.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << node_;
  return e.c_str();
}

void Field::Fail(const std::string& rule) const {
  throw ConfigError(Where() + ": " + path_ + " = " + ValueText() + "; expected " + rule);
}

void Field::FailMessage(const std::string& message) const {
  throw ConfigError(Where() + ": " + path_ + ": " + message);
}

void Field::CheckKeys(const std::set<std::string>& known) const {
  if (!IsDefined()) return;
  if (!node_.IsMap()) {
    std::string list;
    for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
    Fail("a map with fields " + list);
  }
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (known.count(k)) continue;
    std::string list;
    for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
    const std::string near = Nearest(k, std::vector<std::string>(known.begin(), known.end()));
    // Point at the key itself (its value may start on the next line, or be empty).
    const Field key(kv.first, Join(path_, k), file_, mark_, overridden_);
    throw ConfigError(key.Where() + ": unknown field " + key.Path() + "; known fields of " +
                      (path_.empty() ? std::string("the top level") : path_) + ": " + list +
                      (near.empty() ? "" : "; did you mean " + near + "?"));
  }
}

double Field::AsDouble() const {
  if (!node_.IsScalar()) Fail("a number");
  const std::string& s = node_.Scalar();
  // YAML spellings of special values are accepted, plain C spellings too.
  if (s == ".inf" || s == "inf" || s == "+.inf") return INFINITY;
  if (s == "-.inf" || s == "-inf") return -INFINITY;
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (...) {
    Fail("a number");
  }
  if (used != s.size()) Fail("a number");
  if (std::isnan(v)) Fail("a number (not NaN)");
  return v;
}

int Field::AsInt() const {
  const double v = AsDouble();
  if (v != std::floor(v) || std::abs(v) > 2e9) Fail("a whole number");
  return static_cast<int>(v);
}

bool Field::AsBool() const {
  if (!node_.IsScalar()) Fail("true or false");
  const std::string& s = node_.Scalar();
  if (s == "true" || s == "on" || s == "yes") return true;
  if (s == "false" || s == "off" || s == "no") return false;
  Fail("true or false");
}

std::string Field::AsString() const {
  if (!node_.IsScalar()) Fail("a text value");
  return node_.Scalar();
}

std::vector<double> Field::AsDoubles() const {
  std::vector<double> v;
  if (node_.IsScalar()) return {AsDouble()};
  if (!node_.IsSequence()) Fail("a list of numbers");
  for (std::size_t i = 0; i < node_.size(); ++i) v.push_back(At(i).AsDouble());
  return v;
}

std::vector<std::string> Field::AsStrings() const {
  std::vector<std::string> v;
  if (node_.IsScalar()) return {AsString()};
  if (!node_.IsSequence()) Fail("a list of names");
  for (std::size_t i = 0; i < node_.size(); ++i) v.push_back(At(i).AsString());
  return v;
}

double Field::Double(const std::string& key, double fallback) const {
  Field f = (*this)[key];
  return f.IsDefined() ? f.AsDouble() : fallback;
}
int Field::Int(const std::string& key, int fallback) const {
  Field f = (*this)[key];
  return f.IsDefined() ? f.AsInt() : fallback;
}
bool Field::Bool(const std::string& key, bool fallback) const {
  Field f = (*this)[key];
  return f.IsDefined() ? f.AsBool() : fallback;
}
std::string Field::String(const std::string& key, const std::string& fallback) const {
  Field f = (*this)[key];
  return f.IsDefined() ? f.AsString() : fallback;
}
std::vector<double> Field::Doubles(const std::string& key,
                                   const std::vector<double>& fallback) const {
  Field f = (*this)[key];
  return f.IsDefined() ? f.AsDoubles() : fallback;
}

Field LoadYamlText(const std::string& text, const std::string& source,
                   const std::vector<std::string>& overrides) {
  YAML::Node root = ParseChecked(text, source);
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(source + ": expected a YAML mapping at the top level");
  auto keys = std::make_shared<std::vector<std::string>>();
  for (const auto& o : overrides) {
    try {
      ApplyOverride(root, o);
    } catch (const ConfigError& e) {
      throw ConfigError(source + ": " + e.what());
    }
    keys->push_back(o.substr(0, o.find('=')));
  }
  return Field(root, "", std::make_shared<const std::string>(source), YAML::Mark::null_mark(),
               std::move(keys));
}

Field LoadYamlFile(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec) throw ConfigError(path + ": cannot open the file: " + ec.message());
  if (fs::is_directory(st))
    throw ConfigError(path + ": cannot read it: it is a folder, not a file");
  if (fs::is_regular_file(st)) {
    const auto bytes = fs::file_size(path, ec);
    if (!ec && bytes > kYamlMaxBytes) {
      throw ConfigError(path + ": " + std::to_string(bytes) +
                        " bytes; expected a YAML file of at "
                        "most " +
                        std::to_string(kYamlMaxBytes) + " bytes");
    }
  }
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the file: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  if (ss.str().size() > kYamlMaxBytes) {
    throw ConfigError(path + ": expected a YAML file of at most " + std::to_string(kYamlMaxBytes) +
                      " bytes");
  }
  return LoadYamlText(ss.str(), path, overrides);
}

}  // namespace adaptune
