// The declarative schema of a configuration file: every section lists its fields once (key, type,
// unit, default, range, choices, doc). From that one declaration come
//  - the check of a whole document before any value is read (`Validate`): unknown keys with the
//    nearest known one, the type of every value, its range and its choices, with the message
//    "FILE:LINE:COL: PATH = VALUE; expected RULE" built from the declaration;
//  - the key set a parser accepts for a section (`Keys`), so that the parser and the schema
//    cannot disagree on which fields exist;
//  - the reference documentation (`Markdown`) and a JSON Schema (`JsonSchema`, draft-07) for
//    editors' YAML language servers (`adaptune schema simulate|identify|design|pipeline`).
// The parsers (sim_config.cc, identify_spec.cc, design_problem.cc, ...) then read the values into
// their structs and check what a schema cannot state (a field that depends on another, names
// that depend on the plant).
#pragma once

#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "data/yaml_reader.h"

namespace adaptune::schema {

enum class Type {
  kNumber,   // one number
  kInteger,  // one whole number
  kBool,     // true or false
  kString,   // text; with `choices`, one of them
  kNumbers,  // a list of numbers, or one number (applied to every entry)
  kStrings,  // a list of names, or one name
  kSection,  // a map with the fields of `section`
  kMapOf,    // a map from a name (`key_doc`) to a value of `section` (or of `item` when no section)
  kListOf,   // a list of `section` maps
  kAny,      // free-form (described by `doc`); checked by its parser
};

struct Section;

// A closed or half-open interval, stated in the field's unit.
struct Range {
  std::optional<double> min, max;
  bool min_open = false, max_open = false;
  bool IsSet() const { return min || max; }
  bool Contains(double v) const;
  std::string Text(const std::string& unit) const;  // "> 0 s", ">= 1", "within [0, 1]"
};

struct FieldDef {
  std::string key;
  Type type = Type::kAny;
  std::string unit;  // SI unit of the value ("s", "rad/s", "N m"); empty when dimensionless
  std::string doc;
  std::string default_text;          // the default as documented; empty when none or required
  Range range;                       // for numbers: every value of the field (each entry of a list)
  std::vector<std::string> choices;  // for kString/kStrings: the accepted values
  const Section* section = nullptr;  // for kSection, kMapOf, kListOf
  Type item = Type::kAny;            // for kMapOf without a section: the value type
  std::string key_doc;               // for kMapOf: what the keys are ("coordinate name")
  bool required = false;
  bool or_name = false;  // kSection: a name (text) is accepted instead of the map

  // Modifiers, for declarations that read as one line each.
  FieldDef&& Default(std::string text) &&;
  FieldDef&& Required() &&;
  FieldDef&& OrName() &&;
  FieldDef&& AtLeast(double v) &&;
  FieldDef&& Above(double v) &&;
  FieldDef&& AtMost(double v) &&;
  FieldDef&& Below(double v) &&;
  FieldDef&& Within(double lo, double hi) &&;
};

FieldDef Number(std::string key, std::string unit, std::string doc);
FieldDef Integer(std::string key, std::string doc);
FieldDef Flag(std::string key, std::string doc);
FieldDef Text(std::string key, std::string doc);
FieldDef Choice(std::string key, std::vector<std::string> choices, std::string doc);
FieldDef Numbers(std::string key, std::string unit, std::string doc);
FieldDef Names(std::string key, std::string doc);
FieldDef Sub(std::string key, const Section& section, std::string doc);
FieldDef MapOf(std::string key, std::string key_doc, const Section& section, std::string doc);
FieldDef MapOfValues(std::string key, std::string key_doc, Type item, std::string unit,
                     std::string doc);
FieldDef ListOf(std::string key, const Section& section, std::string doc);
FieldDef Any(std::string key, std::string doc);

// A section: a map of fields. A section with variants picks its further fields by the value of
// its discriminator field (trajectory `type`, controller `type`, ...): the fields of a variant
// are the section's own plus the variant's. A discriminator value without a variant is refused
// by `Validate` with the list of variants, unless `open_variants` (then only the section's own
// fields apply, e.g. plant `model` names a plant that needs no extra fields).
struct Section {
  Section() = default;
  Section(std::string title_, std::string doc_, std::vector<FieldDef> fields_,
          std::string discriminator_ = "", std::string default_variant_ = "",
          std::vector<std::pair<std::string, const Section*>> variants_ = {},
          bool open_variants_ = false)
      : title(std::move(title_)),
        doc(std::move(doc_)),
        fields(std::move(fields_)),
        discriminator(std::move(discriminator_)),
        default_variant(std::move(default_variant_)),
        variants(std::move(variants_)),
        open_variants(open_variants_) {}

  std::string title;  // "integrator", "trajectory (type: sine)"
  std::string doc;
  std::vector<FieldDef> fields;
  std::string discriminator;    // empty: no variants
  std::string default_variant;  // the variant when the discriminator is absent
  std::vector<std::pair<std::string, const Section*>> variants;
  bool open_variants = false;

  const FieldDef* Find(const std::string& key) const;
  // The variant for a discriminator value (nullptr when none).
  const Section* Variant(const std::string& value) const;
  // The keys accepted for a discriminator value ("" = the default variant).
  std::set<std::string> Keys(const std::string& variant = "") const;
  // All fields for a discriminator value: the section's own, then the variant's.
  std::vector<const FieldDef*> Fields(const std::string& variant = "") const;
};

// Checks a document (or a section of one) against `section`: unknown keys, types, ranges and
// choices, recursively. Throws ConfigError as Field::Fail does. A field not given is fine here
// unless `required`; defaults are applied by the parsers.
void Validate(const Field& f, const Section& section);

// Field::CheckKeys with the section's keys for the variant the map selects.
void CheckKeys(const Field& f, const Section& section);

// Reference documentation of a schema: one table per section, in the order they are reached.
std::string Markdown(const Section& root, const std::string& title, const std::string& intro);
// JSON Schema (draft-07: what YAML language servers read) of a schema, pretty-printed.
std::string JsonSchema(const Section& root, const std::string& id, const std::string& title);

// "a, b or c".
std::string ChoiceList(const std::vector<std::string>& choices);

}  // namespace adaptune::schema
