// One description of every field of an algorithm's Args struct (docs/design.md rules 7 and 8),
// used four ways: reading a YAML file, writing the resolved config, printing the --help text
// and validating ranges.
//
// An Args struct lists its fields once, in a member template
//   template <class Visitor> void VisitFields(Visitor& v) {
//     v.Int("total_steps", &total_steps, 1, 1e12, "environment steps to train for");
//     ...
//   }
// and the visitors below do the rest. Ranges are closed intervals; a value outside gives an
// InputError naming the field, the value and the range.
#pragma once

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "sloshdock/common/config_node.h"

namespace sloshdock::rl {

// Overwrites the fields present in a YAML map; every value is range-checked.
class ArgsYamlReader {
 public:
  explicit ArgsYamlReader(const ConfigNode& node) : node_(node) {}
  void Int(const char* name, std::int64_t* value, double lo, double hi, const char* doc);
  void Int(const char* name, int* value, double lo, double hi, const char* doc);
  void Real(const char* name, double* value, double lo, double hi, const char* doc);
  void Bool(const char* name, bool* value, const char* doc);
  void Choice(const char* name, std::string* value, const std::vector<std::string>& choices,
              const char* doc);
  void IntList(const char* name, std::vector<int>* value, double lo, double hi, const char* doc);

 private:
  const ConfigNode& node_;
};

// Checks every field of an Args struct built in code (defaults plus command-line overrides).
class ArgsValidator {
 public:
  explicit ArgsValidator(std::string prefix) : prefix_(std::move(prefix)) {}
  void Int(const char* name, std::int64_t* value, double lo, double hi, const char* doc);
  void Int(const char* name, int* value, double lo, double hi, const char* doc);
  void Real(const char* name, double* value, double lo, double hi, const char* doc);
  void Bool(const char*, bool*, const char*) {}
  void Choice(const char* name, std::string* value, const std::vector<std::string>& choices,
              const char* doc);
  void IntList(const char* name, std::vector<int>* value, double lo, double hi, const char* doc);

 private:
  std::string prefix_;
};

// Writes "name: value  # doc" lines (the resolved config; round-trips through the reader).
class ArgsYamlWriter {
 public:
  void Int(const char* name, std::int64_t* value, double lo, double hi, const char* doc);
  void Int(const char* name, int* value, double lo, double hi, const char* doc);
  void Real(const char* name, double* value, double lo, double hi, const char* doc);
  void Bool(const char* name, bool* value, const char* doc);
  void Choice(const char* name, std::string* value, const std::vector<std::string>& choices,
              const char* doc);
  void IntList(const char* name, std::vector<int>* value, double lo, double hi, const char* doc);
  std::string text() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

// Writes one help line per field: name, default, allowed range, doc.
class ArgsHelpWriter {
 public:
  void Int(const char* name, std::int64_t* value, double lo, double hi, const char* doc);
  void Int(const char* name, int* value, double lo, double hi, const char* doc);
  void Real(const char* name, double* value, double lo, double hi, const char* doc);
  void Bool(const char* name, bool* value, const char* doc);
  void Choice(const char* name, std::string* value, const std::vector<std::string>& choices,
              const char* doc);
  void IntList(const char* name, std::vector<int>* value, double lo, double hi, const char* doc);
  std::string text() const { return out_.str(); }

 private:
  void Line(const char* name, const std::string& value, const std::string& range,
            const char* doc);
  std::ostringstream out_;
};

// The fields every algorithm's run has: seed, length and vector-env size.
template <class Visitor>
void VisitRunFields(Visitor& v, std::uint64_t* seed, std::int64_t* total_steps, int* num_envs,
                    int* num_threads) {
  std::int64_t seed_value = static_cast<std::int64_t>(*seed);
  v.Int("seed", &seed_value, 0, 9.0e15, "random seed of the run (networks, sampling, envs)");
  *seed = static_cast<std::uint64_t>(seed_value);
  v.Int("total_steps", total_steps, 1, 1e12, "environment steps to train for (all copies)");
  v.Int("num_envs", num_envs, 1, 4096, "environment copies stepped together");
  v.Int("num_threads", num_threads, 1, 256,
        "worker threads of the vector env (results do not depend on it)");
}

// The periodic-validation fields every algorithm's run has (validation.h): how often, how many
// episodes and from which seed.
template <class Visitor>
void VisitValidationFields(Visitor& v, std::int64_t* every, int* episodes, std::uint64_t* seed) {
  v.Int("validation_every", every, 0, 1e12,
        "environment steps between validations of the deterministic policy, logged in "
        "progress.csv (0 = none)");
  v.Int("validation_episodes", episodes, 1, 1e7, "episodes per validation");
  std::int64_t seed_value = static_cast<std::int64_t>(*seed);
  v.Int("validation_seed", &seed_value, 0, 9.0e15,
        "episode k of every validation starts from seed DeriveSeed(validation_seed, k)");
  *seed = static_cast<std::uint64_t>(seed_value);
}

// An Args struct from a parsed YAML document: defaults, then the document's keys (a top-level
// map of field names); unknown keys and out-of-range values throw InputError.
template <class Args>
Args ArgsFromConfig(const ConfigNode& root) {
  Args args;
  ArgsYamlReader reader(root);
  args.VisitFields(reader);
  root.RequireAllKeysUsed();
  return args;
}

// The same from a YAML file.
template <class Args>
Args LoadArgsFile(const std::string& path) {
  return ArgsFromConfig<Args>(ConfigNode::LoadFile(path));
}

// Throws InputError naming the first out-of-range field.
template <class Args>
void ValidateArgs(Args args) {
  ArgsValidator validator("");
  args.VisitFields(validator);
}

template <class Args>
std::string ArgsToYaml(Args args) {
  ArgsYamlWriter writer;
  args.VisitFields(writer);
  return writer.text();
}

template <class Args>
std::string ArgsHelp(Args args) {
  ArgsHelpWriter writer;
  args.VisitFields(writer);
  return writer.text();
}

}  // namespace sloshdock::rl
