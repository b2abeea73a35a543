#include "data/config_schema.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace adaptune::schema {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

FieldDef Make(std::string key, Type type, std::string unit, std::string doc) {
  FieldDef f;
  f.key = std::move(key);
  f.type = type;
  f.unit = std::move(unit);
  f.doc = std::move(doc);
  return f;
}

// What a value of `type` looks like, for messages and the reference tables.
std::string TypeText(const FieldDef& f) {
  switch (f.type) {
    case Type::kNumber:
      return "number";
    case Type::kInteger:
      return "integer";
    case Type::kBool:
      return "true/false";
    case Type::kString:
      return f.choices.empty() ? "text" : "choice";
    case Type::kNumbers:
      return "number or list";
    case Type::kStrings:
      return "name or list";
    case Type::kSection:
      return f.or_name ? "name or map" : "map";
    case Type::kMapOf:
      return "map: " + f.key_doc + " →";
    case Type::kListOf:
      return "list of maps";
    case Type::kAny:
      return "see description";
  }
  return "";
}

void CheckNumber(const Field& v, double x, const FieldDef& f) {
  if (!f.range.Contains(x)) v.Fail(f.range.Text(f.unit));
}

void CheckChoice(const Field& v, const std::string& s, const FieldDef& f) {
  if (f.choices.empty()) return;
  std::string list;
  for (const auto& c : f.choices) {
    if (c == s) return;
    list += (list.empty() ? "" : ", ") + c;
  }
  v.Fail("one of " + list);
}

void ValidateScalar(const Field& v, const FieldDef& f, Type type) {
  switch (type) {
    case Type::kNumber:
      CheckNumber(v, v.AsDouble(), f);
      return;
    case Type::kInteger:
      CheckNumber(v, v.AsInt(), f);
      return;
    case Type::kBool:
      v.AsBool();
      return;
    case Type::kString:
      CheckChoice(v, v.AsString(), f);
      return;
    case Type::kNumbers:
      if (v.IsSequence()) {
        for (std::size_t i = 0; i < v.Size(); ++i) CheckNumber(v.At(i), v.At(i).AsDouble(), f);
      } else {
        CheckNumber(v, v.AsDouble(), f);
      }
      return;
    case Type::kStrings:
      if (v.IsSequence()) {
        for (std::size_t i = 0; i < v.Size(); ++i) CheckChoice(v.At(i), v.At(i).AsString(), f);
      } else {
        CheckChoice(v, v.AsString(), f);
      }
      return;
    default:
      return;
  }
}

void ValidateValue(const Field& v, const FieldDef& f) {
  switch (f.type) {
    case Type::kSection:
      if (f.or_name && v.IsScalar()) {
        v.AsString();
        return;
      }
      Validate(v, *f.section);
      return;
    case Type::kMapOf:
      if (!v.IsMap()) v.Fail("a map from " + f.key_doc);
      for (const auto& key : v.Keys()) {
        if (f.section)
          Validate(v[key], *f.section);
        else
          ValidateScalar(v[key], f, f.item);
      }
      return;
    case Type::kListOf:
      if (!v.IsSequence()) v.Fail("a list of maps (" + f.section->title + ")");
      for (std::size_t i = 0; i < v.Size(); ++i) Validate(v.At(i), *f.section);
      return;
    case Type::kAny:
      return;
    default:
      ValidateScalar(v, f, f.type);
  }
}

// The variant a map selects: its discriminator's value, the default variant when absent.
std::string SelectedVariant(const Field& f, const Section& s) {
  if (s.discriminator.empty() || !f.IsMap()) return "";
  const Field d = f[s.discriminator];
  if (!d.IsDefined()) return s.default_variant;
  const std::string value = d.AsString();
  if (s.Variant(value) || s.open_variants) return value;
  std::string names;
  for (const auto& [name, section] : s.variants) names += (names.empty() ? "" : ", ") + name;
  d.Fail("one of " + names);
}

// ---- Markdown -----------------------------------------------------------------------------

std::string Anchor(const std::string& title) {
  std::string a;
  for (char c : title) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      a += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if ((c == ' ' || c == '-' || c == '_') && !a.empty() && a.back() != '-')
      a += '-';
  }
  while (!a.empty() && a.back() == '-') a.pop_back();
  return a;
}

std::string Cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string RuleText(const FieldDef& f) {
  std::string r;
  if (f.range.IsSet()) r = f.range.Text("");
  if (!f.choices.empty()) r += (r.empty() ? "" : "; ") + ChoiceList(f.choices);
  return r;
}

class MarkdownWriter {
 public:
  void Write(const Section& s) {
    std::vector<const Section*> queue = {&s};
    std::set<const Section*> seen = {&s};
    for (std::size_t i = 0; i < queue.size(); ++i) {
      const Section& cur = *queue[i];
      Table(cur, cur.fields, cur.title);
      for (const auto& [name, variant] : cur.variants) {
        Table(*variant, variant->fields, variant->title);
        Enqueue(*variant, queue, seen);
      }
      Enqueue(cur, queue, seen);
    }
  }
  std::string Text() const { return out_.str(); }

 private:
  static void Enqueue(const Section& s, std::vector<const Section*>& queue,
                      std::set<const Section*>& seen) {
    for (const auto& f : s.fields)
      if (f.section && seen.insert(f.section).second) queue.push_back(f.section);
    for (const auto& [name, variant] : s.variants)
      for (const auto& f : variant->fields)
        if (f.section && seen.insert(f.section).second) queue.push_back(f.section);
  }

  void Table(const Section& s, const std::vector<FieldDef>& fields, const std::string& title) {
    out_ << "## " << title << "\n\n";
    if (!s.doc.empty()) out_ << s.doc << "\n\n";
    if (!s.discriminator.empty()) {
      out_ << "Further fields by `" << s.discriminator << "`:";
      for (const auto& [name, variant] : s.variants)
        out_ << " [" << name << "](#" << Anchor(variant->title) << ")";
      if (!s.default_variant.empty())
        out_ << " (without `" << s.discriminator << "`: " << s.default_variant << ")";
      out_ << ".\n\n";
    }
    if (fields.empty()) {
      out_ << "No further fields.\n\n";
      return;
    }
    out_ << "| field | type | unit | default | range / choices | description |\n";
    out_ << "| --- | --- | --- | --- | --- | --- |\n";
    for (const auto& f : fields) {
      std::string type = TypeText(f);
      if (f.section) type += " [" + f.section->title + "](#" + Anchor(f.section->title) + ")";
      std::string def = f.required ? "**required**" : f.default_text;
      out_ << "| `" << f.key << "` | " << Cell(type) << " | " << Cell(f.unit) << " | " << Cell(def)
           << " | " << Cell(RuleText(f)) << " | " << Cell(f.doc) << " |\n";
    }
    out_ << "\n";
  }

  std::ostringstream out_;
};

// ---- JSON Schema --------------------------------------------------------------------------

using nlohmann::ordered_json;

class JsonSchemaWriter {
 public:
  ordered_json Root(const Section& s) {
    ordered_json ref = Ref(s);
    while (!pending_.empty()) {
      const Section* p = pending_.back();
      pending_.pop_back();
      defs_[names_.at(p)] = Object(*p);
    }
    return ref;
  }
  ordered_json Defs() const {
    ordered_json d = ordered_json::object();
    for (const auto& [name, value] : defs_) d[name] = value;
    return d;
  }

 private:
  ordered_json Ref(const Section& s) {
    auto it = names_.find(&s);
    if (it == names_.end()) {
      std::string name = Anchor(s.title);
      while (used_.count(name)) name += "_";
      used_.insert(name);
      it = names_.emplace(&s, name).first;
      pending_.push_back(&s);
    }
    return {{"$ref", "#/definitions/" + it->second}};
  }

  static void AddRange(ordered_json& j, const Range& r) {
    if (r.min) j[r.min_open ? "exclusiveMinimum" : "minimum"] = *r.min;
    if (r.max) j[r.max_open ? "exclusiveMaximum" : "maximum"] = *r.max;
  }

  static ordered_json Scalar(const FieldDef& f, Type type) {
    ordered_json j;
    switch (type) {
      case Type::kNumber:
        j["type"] = "number";
        AddRange(j, f.range);
        return j;
      case Type::kInteger:
        j["type"] = "integer";
        AddRange(j, f.range);
        return j;
      case Type::kBool:
        j["type"] = "boolean";
        return j;
      case Type::kString:
        if (f.choices.empty())
          j["type"] = "string";
        else
          j["enum"] = f.choices;
        return j;
      case Type::kNumbers: {
        ordered_json one = Scalar(f, Type::kNumber);
        return {{"anyOf", {one, {{"type", "array"}, {"items", one}}}}};
      }
      case Type::kStrings: {
        ordered_json one = Scalar(f, Type::kString);
        return {{"anyOf", {one, {{"type", "array"}, {"items", one}}}}};
      }
      default:
        return ordered_json::object();
    }
  }

  static std::string Description(const FieldDef& f) {
    std::string d = f.doc;
    if (!f.unit.empty()) d += " [" + f.unit + "]";
    if (!f.default_text.empty()) d += " (default: " + f.default_text + ")";
    return d;
  }

  static void AddDefault(ordered_json& j, const FieldDef& f) {
    if (f.default_text.empty()) return;
    try {
      const YAML::Node n = YAML::Load(f.default_text);
      if (!n.IsScalar()) return;
      if (f.type == Type::kNumber || f.type == Type::kInteger) {
        std::size_t used = 0;
        const double v = std::stod(n.Scalar(), &used);
        if (used == n.Scalar().size() && std::isfinite(v)) j["default"] = v;
      } else if (f.type == Type::kBool) {
        if (n.Scalar() == "true") j["default"] = true;
        if (n.Scalar() == "false") j["default"] = false;
      } else if (f.type == Type::kString) {
        j["default"] = n.Scalar();
      }
    } catch (...) {
      // A descriptive default ("the trajectory's duration") has no JSON value.
    }
  }

  ordered_json Value(const FieldDef& f) {
    ordered_json j;
    switch (f.type) {
      case Type::kSection:
        j = Ref(*f.section);
        break;
      case Type::kMapOf:
        j["type"] = "object";
        j["additionalProperties"] = f.section ? Ref(*f.section) : Scalar(f, f.item);
        break;
      case Type::kListOf:
        j["type"] = "array";
        j["items"] = Ref(*f.section);
        break;
      default:
        j = Scalar(f, f.type);
    }
    // A $ref with siblings is ignored by draft-07 readers: wrap it.
    if (j.contains("$ref")) j = {{f.or_name ? "anyOf" : "allOf", {j}}};
    if (f.or_name) j["anyOf"].push_back({{"type", "string"}});
    j["description"] = Description(f);
    AddDefault(j, f);
    return j;
  }

  ordered_json Properties(const std::vector<const FieldDef*>& fields, ordered_json* required) {
    ordered_json props = ordered_json::object();
    for (const FieldDef* f : fields) {
      props[f->key] = Value(*f);
      if (f->required) required->push_back(f->key);
    }
    return props;
  }

  ordered_json Branch(const Section& s, const std::string& variant, bool discriminator_required) {
    ordered_json required = ordered_json::array();
    ordered_json j = {{"type", "object"}};
    j["properties"] = Properties(s.Fields(variant), &required);
    j["properties"][s.discriminator]["const"] = variant;
    if (discriminator_required &&
        std::find(required.begin(), required.end(), s.discriminator) == required.end())
      required.push_back(s.discriminator);
    if (!required.empty()) j["required"] = required;
    j["additionalProperties"] = false;
    return j;
  }

  ordered_json Object(const Section& s) {
    ordered_json j = {{"title", s.title}};
    if (!s.doc.empty()) j["description"] = s.doc;
    if (s.discriminator.empty()) {
      ordered_json required = ordered_json::array();
      j["type"] = "object";
      j["properties"] = Properties(s.Fields(), &required);
      if (!required.empty()) j["required"] = required;
      j["additionalProperties"] = false;
      return j;
    }
    ordered_json branches = ordered_json::array();
    std::vector<std::string> names;
    for (const auto& [name, variant] : s.variants) {
      branches.push_back(Branch(s, name, name != s.default_variant));
      names.push_back(name);
    }
    if (s.open_variants) {  // any other value: the section's own fields only
      ordered_json required = ordered_json::array();
      ordered_json other = {{"type", "object"}};
      other["properties"] = Properties(s.Fields("\x01"), &required);
      other["properties"][s.discriminator]["not"] = {{"enum", names}};
      if (!required.empty()) other["required"] = required;
      other["additionalProperties"] = false;
      branches.push_back(other);
    }
    j["oneOf"] = branches;
    return j;
  }

  std::map<const Section*, std::string> names_;
  std::set<std::string> used_;
  std::vector<const Section*> pending_;
  std::map<std::string, ordered_json> defs_;
};

}  // namespace

bool Range::Contains(double v) const {
  if (min && !(min_open ? v > *min : v >= *min)) return false;
  if (max && !(max_open ? v < *max : v <= *max)) return false;
  return !std::isnan(v);
}

std::string Range::Text(const std::string& unit) const {
  const std::string u = unit.empty() ? "" : " " + unit;
  if (min && max)
    return "within " + std::string(min_open ? "(" : "[") + Num(*min) + ", " + Num(*max) +
           (max_open ? ")" : "]") + u;
  if (min) return (min_open ? "> " : ">= ") + Num(*min) + u;
  if (max) return (max_open ? "< " : "<= ") + Num(*max) + u;
  return "a number";
}

FieldDef&& FieldDef::Default(std::string text) && {
  default_text = std::move(text);
  return std::move(*this);
}
FieldDef&& FieldDef::OrName() && {
  or_name = true;
  return std::move(*this);
}
FieldDef&& FieldDef::Required() && {
  required = true;
  return std::move(*this);
}
FieldDef&& FieldDef::AtLeast(double v) && {
  range.min = v;
  range.min_open = false;
  return std::move(*this);
}
FieldDef&& FieldDef::Above(double v) && {
  range.min = v;
  range.min_open = true;
  return std::move(*this);
}
FieldDef&& FieldDef::AtMost(double v) && {
  range.max = v;
  range.max_open = false;
  return std::move(*this);
}
FieldDef&& FieldDef::Below(double v) && {
  range.max = v;
  range.max_open = true;
  return std::move(*this);
}
FieldDef&& FieldDef::Within(double lo, double hi) && {
  range.min = lo;
  range.max = hi;
  return std::move(*this);
}

FieldDef Number(std::string key, std::string unit, std::string doc) {
  return Make(std::move(key), Type::kNumber, std::move(unit), std::move(doc));
}
FieldDef Integer(std::string key, std::string doc) {
  return Make(std::move(key), Type::kInteger, "", std::move(doc));
}
FieldDef Flag(std::string key, std::string doc) {
  return Make(std::move(key), Type::kBool, "", std::move(doc));
}
FieldDef Text(std::string key, std::string doc) {
  return Make(std::move(key), Type::kString, "", std::move(doc));
}
FieldDef Choice(std::string key, std::vector<std::string> choices, std::string doc) {
  FieldDef f = Make(std::move(key), Type::kString, "", std::move(doc));
  f.choices = std::move(choices);
  return f;
}
FieldDef Numbers(std::string key, std::string unit, std::string doc) {
  return Make(std::move(key), Type::kNumbers, std::move(unit), std::move(doc));
}
FieldDef Names(std::string key, std::string doc) {
  return Make(std::move(key), Type::kStrings, "", std::move(doc));
}
FieldDef Sub(std::string key, const Section& section, std::string doc) {
  FieldDef f = Make(std::move(key), Type::kSection, "", std::move(doc));
  f.section = &section;
  return f;
}
FieldDef MapOf(std::string key, std::string key_doc, const Section& section, std::string doc) {
  FieldDef f = Make(std::move(key), Type::kMapOf, "", std::move(doc));
  f.section = &section;
  f.key_doc = std::move(key_doc);
  return f;
}
FieldDef MapOfValues(std::string key, std::string key_doc, Type item, std::string unit,
                     std::string doc) {
  FieldDef f = Make(std::move(key), Type::kMapOf, std::move(unit), std::move(doc));
  f.item = item;
  f.key_doc = std::move(key_doc);
  return f;
}
FieldDef ListOf(std::string key, const Section& section, std::string doc) {
  FieldDef f = Make(std::move(key), Type::kListOf, "", std::move(doc));
  f.section = &section;
  return f;
}
FieldDef Any(std::string key, std::string doc) {
  return Make(std::move(key), Type::kAny, "", std::move(doc));
}

const FieldDef* Section::Find(const std::string& key) const {
  for (const auto& f : fields)
    if (f.key == key) return &f;
  return nullptr;
}

const Section* Section::Variant(const std::string& value) const {
  for (const auto& [name, section] : variants)
    if (name == value) return section;
  return nullptr;
}

std::vector<const FieldDef*> Section::Fields(const std::string& variant) const {
  std::vector<const FieldDef*> out;
  for (const auto& f : fields) out.push_back(&f);
  const Section* v = Variant(variant.empty() ? default_variant : variant);
  if (v)
    for (const auto& f : v->fields) out.push_back(&f);
  return out;
}

std::set<std::string> Section::Keys(const std::string& variant) const {
  std::set<std::string> keys;
  for (const FieldDef* f : Fields(variant)) keys.insert(f->key);
  return keys;
}

namespace {

// Field::CheckKeys for the selected variant, but a key of another variant is named as such
// ("belongs to type pd, not slotine_li") rather than as unknown.
void CheckVariantKeys(const Field& f, const Section& section, const std::string& variant) {
  const std::set<std::string> keys = section.Keys(variant);
  if (f.IsMap() && !section.discriminator.empty()) {
    for (const auto& key : f.Keys()) {
      if (keys.count(key)) continue;
      std::vector<std::string> owners;
      for (const auto& [name, v] : section.variants)
        if (v->Find(key)) owners.push_back(name);
      if (owners.empty()) continue;
      const std::string selected = variant.empty() ? "(none)" : variant;
      f[key].FailMessage("belongs to " + section.discriminator + " " + ChoiceList(owners) +
                         ", not " + selected);
    }
  }
  f.CheckKeys(keys);
}

}  // namespace

void CheckKeys(const Field& f, const Section& section) {
  CheckVariantKeys(f, section, SelectedVariant(f, section));
}

void Validate(const Field& f, const Section& section) {
  if (!f.IsDefined()) return;
  const std::string variant = SelectedVariant(f, section);
  CheckVariantKeys(f, section, variant);
  for (const FieldDef* def : section.Fields(variant)) {
    const Field v = f[def->key];
    if (v.IsDefined()) ValidateValue(v, *def);
  }
}

std::string Markdown(const Section& root, const std::string& title, const std::string& intro) {
  MarkdownWriter w;
  w.Write(root);
  return "# " + title + "\n\n" + intro + "\n\n" + w.Text();
}

std::string JsonSchema(const Section& root, const std::string& id, const std::string& title) {
  JsonSchemaWriter w;
  ordered_json ref = w.Root(root);
  ordered_json j;
  j["$schema"] = "http://json-schema.org/draft-07/schema#";
  j["$id"] = id;
  j["title"] = title;
  j["allOf"] = {ref};
  j["definitions"] = w.Defs();
  return j.dump(2) + "\n";
}

std::string ChoiceList(const std::vector<std::string>& choices) {
  std::string s;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) s += i + 1 == choices.size() ? " or " : ", ";
    s += choices[i];
  }
  return s;
}

}  // namespace adaptune::schema
