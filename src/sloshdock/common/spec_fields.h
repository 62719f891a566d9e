// One field list per config spec (docs/design.md rule 8), from which reading, validation and
// YAML writing derive, as rl/io/args_fields.h does for the RL args.
//
// A spec lists its fields once, in a function template of its .cc file:
//   template <class Fields>
//   void VisitScenarioFields(Fields& f, DockingScenarioSpec& s) {
//     f.Section("scenario", [&] {
//       f.Vector("target_port", &s.target_port);
//       f.Number("keep_out_radius", &s.keep_out_radius, Allowed::Positive());
//     });
//   }
// and the three visitors below do the rest:
//   SpecReader     overwrites the fields present in a YAML document (ConfigNode), no checks;
//   SpecValidator  checks each field against its Allowed range, naming it by its full path
//                  ("scenario.keep_out_radius"; list entries "reward.action[2]");
//   SpecYamlWriter writes "name: value" lines, sections indented by two spaces, that read back
//                  to the same spec.
// What no single field can say (one field bounded by another, a choice allowed only with
// another) stays a plain check after the walk.
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/error.h"

namespace sloshdock {

// The values a number may take; every kind also requires a finite number.
class Allowed {
 public:
  static Allowed Finite() { return Allowed(Kind::kFinite, 0.0, 0.0); }
  static Allowed Positive() { return Allowed(Kind::kPositive, 0.0, 0.0); }        // > 0
  static Allowed NonNegative() { return Allowed(Kind::kNonNegative, 0.0, 0.0); }  // >= 0
  static Allowed In(double lo, double hi) { return Allowed(Kind::kClosed, lo, hi); }    // [lo, hi]
  static Allowed InOpen(double lo, double hi) { return Allowed(Kind::kOpen, lo, hi); }  // (lo, hi)
  static Allowed InLeftOpen(double lo, double hi) { return Allowed(Kind::kLeftOpen, lo, hi); }  // (lo, hi]
  // [lo, hi); with `hi_field`, the message names the field the bound comes from
  // ("[0, task.pushes.period = 18)").
  static Allowed InRightOpen(double lo, double hi, std::string hi_field = "") {
    Allowed allowed(Kind::kRightOpen, lo, hi);
    allowed.hi_field_ = std::move(hi_field);
    return allowed;
  }
  // No check at all (a value that may even be infinite, checked against another after the walk).
  static Allowed Any() { return Allowed(Kind::kAny, 0.0, 0.0); }
  // Throws InputError "field 'FIELD' = VALUE is out of range: allowed RANGE".
  void Check(const std::string& field, double value) const;

 private:
  enum class Kind { kAny, kFinite, kPositive, kNonNegative, kClosed, kOpen, kLeftOpen, kRightOpen };
  Allowed(Kind kind, double lo, double hi) : kind_(kind), lo_(lo), hi_(hi) {}
  Kind kind_;
  double lo_;
  double hi_;
  std::string hi_field_;
};

// One allowed word of a choice and the value it stands for.
template <class Enum>
struct ChoiceItem {
  const char* word;
  Enum value;
};

// How a writer prints a number: with 17 significant digits (std::ostream precision 17, as
// "0.10000000000000001"), or in the shortest form that reads back to the same double ("0.1").
// Both round-trip; a spec keeps the one its resolved files have always had, so that their
// content hashes (job fingerprints) stay the same.
enum class NumberStyle { kDigits17, kShortest };

// An "auto" number: a negative value stands for the word auto (a value the model derives).
// kWritten writes "auto"; kOmitted leaves the key out of the YAML.
enum class AutoWrite { kWritten, kOmitted };

// A path field in YAML: kQuotedEmpty writes "" when empty, kOmitted leaves an empty one out.
enum class EmptyPath { kQuotedEmpty, kOmitted };

// A number, or the range [low, high] it is drawn from (YAML: 5 or [2, 8]); a range of one value
// is the number.
struct NumberOrRange {
  NumberOrRange(double value = 0.0) : low(value), high(value) {}  // NOLINT: a number is a range of one
  NumberOrRange(double low_value, double high_value) : low(low_value), high(high_value) {}
  bool drawn() const { return high != low; }
  double low;
  double high;
};

class SpecReader {
 public:
  // `config_folder`: where relative paths of Path fields are taken from ("" = the current
  // directory).
  explicit SpecReader(const ConfigNode& root, std::string config_folder = "")
      : config_folder_(std::move(config_folder)) {
    nodes_.push_back(root);
  }
  // Visits `body` inside the map `name` when the document has it.
  template <class Body>
  void Section(const std::string& name, Body&& body) {
    if (!node().Has(name)) return;
    nodes_.push_back(node().Child(name));
    body();
    nodes_.pop_back();
  }
  void Number(const std::string& name, double* value, Allowed = Allowed::Finite(),
              NumberStyle = NumberStyle::kDigits17) {
    node().Read(name, value);
  }
  void Number(const std::string& name, int* value, Allowed = Allowed::Finite()) { node().Read(name, value); }
  // A number read under `name`, or under `old_name` (the field's name before a rename).
  void Renamed(const std::string& name, const std::string& old_name, double* value, Allowed = Allowed::Finite()) {
    node().ReadRenamed(name, old_name, value);
  }
  void NumberOrAuto(const std::string& name, double* value, AutoWrite = AutoWrite::kWritten,
                    NumberStyle = NumberStyle::kShortest);
  // A number that may be left out: `absent` stands for the missing key.
  void Optional(const std::string& name, double* value, double /*absent*/, Allowed = Allowed::Finite()) {
    node().Read(name, value);
  }
  // A number or a two-number range (NumberOrRange).
  void Range(const std::string& name, NumberOrRange* value, Allowed = Allowed::Finite());
  void Flag(const std::string& name, bool* value) { node().Read(name, value); }
  void Vector(const std::string& name, Eigen::Vector3d* value, Allowed = Allowed::Finite()) {
    node().Read(name, value);
  }
  // `size` numbers; with `one_for_all`, one number also gives every entry.
  void List(const std::string& name, double* values, int size, Allowed = Allowed::Finite(),
            NumberStyle = NumberStyle::kShortest, bool one_for_all = false);
  template <class Enum>
  void Choice(const std::string& name, Enum* value, std::initializer_list<ChoiceItem<Enum>> items) {
    std::vector<std::string> words;
    const char* current = nullptr;
    for (const ChoiceItem<Enum>& item : items) {
      words.push_back(item.word);
      if (item.value == *value) current = item.word;
    }
    std::string word = current != nullptr ? current : "";
    node().ReadChoice(name, words, &word);
    for (const ChoiceItem<Enum>& item : items) {
      if (word == item.word) *value = item.value;
    }
  }
  // A word of `words` stored as text ("" may be one of them).
  void Word(const std::string& name, std::string* value, const std::vector<std::string>& words) {
    if (node().Has(name)) node().ReadChoice(name, words, value);
  }
  // A file path, stored absolute (relative ones from the config folder); a "builtin:" name or ""
  // is kept as it is.
  void Path(const std::string& name, std::string* value, EmptyPath = EmptyPath::kQuotedEmpty);
  // A YAML sequence of records, each visited by `fields(visitor, record)`; present, it replaces
  // the list. A record starts as `prototype`.
  template <class Record, class Fields>
  void Records(const std::string& name, std::vector<Record>* records, const Record& prototype,
               Fields&& fields) {
    if (!node().Has(name)) return;
    records->clear();
    for (const ConfigNode& item : node().Sequence(name)) {
      Record record = prototype;
      SpecReader reader(item, config_folder_);
      fields(reader, record);
      records->push_back(record);
    }
  }
  // A check no Allowed states, at its place in the walk: run by the validator only.
  template <class Body>
  void Check(Body&&) {}
  const ConfigNode& node() const { return nodes_.back(); }

 private:
  std::vector<ConfigNode> nodes_;
  std::string config_folder_;
};

class SpecValidator {
 public:
  // `prefix`: the path the field names start with ("" for a spec read from the document root,
  // "thrusters" for a section checked on its own).
  explicit SpecValidator(std::string prefix = "") { path_.push_back(std::move(prefix)); }
  template <class Body>
  void Section(const std::string& name, Body&& body) {
    path_.push_back(FieldName(name));
    body();
    path_.pop_back();
  }
  void Number(const std::string& name, double* value, Allowed allowed = Allowed::Finite(),
              NumberStyle = NumberStyle::kDigits17) {
    allowed.Check(FieldName(name), *value);
  }
  void Number(const std::string& name, int* value, Allowed allowed = Allowed::Finite()) {
    allowed.Check(FieldName(name), *value);
  }
  void Renamed(const std::string& name, const std::string&, double* value, Allowed allowed = Allowed::Finite()) {
    allowed.Check(FieldName(name), *value);
  }
  void NumberOrAuto(const std::string&, double*, AutoWrite = AutoWrite::kWritten,
                    NumberStyle = NumberStyle::kShortest) {}
  void Optional(const std::string& name, double* value, double absent, Allowed allowed = Allowed::Finite()) {
    if (*value != absent) allowed.Check(FieldName(name), *value);
  }
  // Both ends are checked ("name[0]", "name[1]"), and low <= high.
  void Range(const std::string& name, NumberOrRange* value, Allowed each = Allowed::Finite());
  void Flag(const std::string&, bool*) {}
  // Each entry is checked as "name[i]".
  void Vector(const std::string& name, Eigen::Vector3d* value, Allowed each = Allowed::Finite()) {
    List(name, value->data(), 3, each);
  }
  void List(const std::string& name, double* values, int size, Allowed allowed = Allowed::Finite(),
            NumberStyle = NumberStyle::kShortest, bool = false) {
    for (int i = 0; i < size; ++i) allowed.Check(FieldName(name) + "[" + std::to_string(i) + "]", values[i]);
  }
  template <class Enum>
  void Choice(const std::string&, Enum*, std::initializer_list<ChoiceItem<Enum>>) {}
  void Word(const std::string&, std::string*, const std::vector<std::string>&) {}
  void Path(const std::string&, std::string*, EmptyPath = EmptyPath::kQuotedEmpty) {}
  template <class Body>
  void Check(Body&& check) {
    check();
  }
  template <class Record, class Fields>
  void Records(const std::string& name, std::vector<Record>* records, const Record&, Fields&& fields) {
    for (std::size_t k = 0; k < records->size(); ++k) {
      SpecValidator item(FieldName(name) + "[" + std::to_string(k) + "]");
      fields(item, (*records)[k]);
    }
  }

 private:
  std::string FieldName(const std::string& name) const {
    return path_.back().empty() ? name : path_.back() + "." + name;
  }
  std::vector<std::string> path_;
};

class SpecYamlWriter {
 public:
  // `style`: how Number fields are printed (lists say their own).
  explicit SpecYamlWriter(NumberStyle style = NumberStyle::kDigits17) : style_(style) {}
  template <class Body>
  void Section(const std::string& name, Body&& body) {
    Key(name);
    out_ << "\n";
    indent_ += "  ";
    body();
    indent_.resize(indent_.size() - 2);
  }
  void Number(const std::string& name, double* value, Allowed = Allowed::Finite()) {
    Line(name, Format(*value, style_));
  }
  // A number printed in `style` whatever the writer's.
  void Number(const std::string& name, double* value, Allowed, NumberStyle style) {
    Line(name, Format(*value, style));
  }
  void Number(const std::string& name, int* value, Allowed = Allowed::Finite()) {
    Line(name, std::to_string(*value));
  }
  void Renamed(const std::string& name, const std::string&, double* value, Allowed = Allowed::Finite()) {
    Line(name, Format(*value, style_));
  }
  // A set number is printed in `style`; an auto one as `write` says.
  void NumberOrAuto(const std::string& name, double* value, AutoWrite write = AutoWrite::kWritten,
                    NumberStyle style = NumberStyle::kShortest);
  // Left out when it is `absent`.
  void Optional(const std::string& name, double* value, double absent, Allowed = Allowed::Finite()) {
    if (*value != absent) Line(name, Format(*value, style_));
  }
  // "name: 5", or "name: [2, 8]" for a range.
  void Range(const std::string& name, NumberOrRange* value, Allowed = Allowed::Finite()) {
    Line(name, value->drawn() ? "[" + Format(value->low, style_) + ", " + Format(value->high, style_) + "]"
                              : Format(value->low, style_));
  }
  void Flag(const std::string& name, bool* value) { Line(name, *value ? "true" : "false"); }
  void Vector(const std::string& name, Eigen::Vector3d* value, Allowed = Allowed::Finite()) {
    Line(name, YamlList(*value));
  }
  void List(const std::string& name, double* values, int size, Allowed = Allowed::Finite(),
            NumberStyle style = NumberStyle::kShortest, bool = false);
  template <class Enum>
  void Choice(const std::string& name, Enum* value, std::initializer_list<ChoiceItem<Enum>> items) {
    for (const ChoiceItem<Enum>& item : items) {
      if (item.value == *value) return Line(name, item.word);
    }
    SLOSHDOCK_ASSERT(false, "a choice field holds a value that has no word");
  }
  void Word(const std::string& name, std::string* value, const std::vector<std::string>&) {
    Line(name, value->empty() ? "\"\"" : *value);
  }
  void Path(const std::string& name, std::string* value, EmptyPath empty = EmptyPath::kQuotedEmpty);
  // Records as a flow sequence: "name: [{a: 1, b: 2}, {a: 3, b: 4}]".
  template <class Record, class Fields>
  void Records(const std::string& name, std::vector<Record>* records, const Record&, Fields&& fields) {
    std::string text = "[";
    for (std::size_t k = 0; k < records->size(); ++k) {
      SpecYamlWriter item(style_);
      item.flow_ = true;
      fields(item, (*records)[k]);
      text += (k ? ", {" : "{") + item.out_.str() + "}";
    }
    Line(name, text + "]");
  }
  template <class Body>
  void Check(Body&&) {}
  std::string text() const { return out_.str(); }
  // A number as this writer prints it.
  static std::string Format(double value, NumberStyle style);

 private:
  void Key(const std::string& name);
  void Line(const std::string& name, const std::string& value);
  NumberStyle style_;
  std::ostringstream out_;
  std::string indent_;
  bool flow_ = false;     // inside a flow record: "a: 1, b: 2"
  bool first_ = true;     // no field written yet (flow records)
};

// The three uses of a field list `visit`, a callable visit(fields, spec) such as
//   [](auto& f, MpcSpec& s) { VisitMpcFields(f, s); }

// Overwrites the fields of `*spec` that the document `root` holds (no checks).
template <class Spec, class Visit>
void ReadSpecFields(const ConfigNode& root, Spec* spec, Visit&& visit, const std::string& config_folder = "") {
  SpecReader reader(root, config_folder);
  visit(reader, *spec);
}

// Checks every field of `spec` (InputError naming the first bad one, after `prefix`).
template <class Spec, class Visit>
void ValidateSpecFields(const Spec& spec, Visit&& visit, const std::string& prefix = "") {
  Spec copy = spec;  // the visitors take the fields by pointer; validating changes none
  SpecValidator validator(prefix);
  visit(validator, copy);
}

// Every field of `spec` as YAML.
template <class Spec, class Visit>
std::string SpecFieldsToYaml(const Spec& spec, Visit&& visit, NumberStyle style = NumberStyle::kDigits17) {
  Spec copy = spec;
  SpecYamlWriter writer(style);
  visit(writer, copy);
  return writer.text();
}

}  // namespace sloshdock
