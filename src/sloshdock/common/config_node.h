// A YAML config reader that names every bad field (docs/design.md rules 4 and 8).
//
// Spec structs keep their in-class defaults; a ConfigNode overwrites only the keys present in
// the file. Every key read is recorded, so that RequireAllKeysUsed() can reject a misspelt or
// unknown key with its full path ("tank.fil"). All errors are InputError with one-line messages.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace sloshdock {

class ConfigNode {
 public:
  // Loads a YAML file. Throws InputError when the file is missing, unreadable or not YAML.
  static ConfigNode LoadFile(const std::string& path);
  // Parses YAML text; `origin` names the source in messages.
  static ConfigNode Parse(const std::string& text, const std::string& origin);

  ConfigNode(const ConfigNode&);
  ConfigNode& operator=(const ConfigNode&);
  ~ConfigNode();

  // Full dotted path of this node, "" for the root.
  const std::string& path() const { return path_; }
  // Full dotted path of a key of this node.
  std::string PathOf(const std::string& key) const;

  bool Has(const std::string& key) const;
  // The map under `key`; throws InputError if it is absent or not a map.
  ConfigNode Child(const std::string& key) const;
  // The elements of the sequence under `key` (empty if absent).
  std::vector<ConfigNode> Sequence(const std::string& key) const;

  // Each Read overwrites *value when the key is present and leaves it untouched otherwise.
  // Numbers must be finite; vectors must have the stated length.
  void Read(const std::string& key, double* value) const;
  void Read(const std::string& key, int* value) const;
  void Read(const std::string& key, bool* value) const;
  void Read(const std::string& key, std::string* value) const;
  void Read(const std::string& key, Eigen::Vector3d* value) const;
  void Read(const std::string& key, std::vector<double>* value) const;
  // Reads `key`, or `old_key`, the name the same field had before it was renamed, so that
  // existing files still load. Reading `old_key` prints a one-line deprecation notice on stderr
  // (once per origin and key in a process); both keys present is an InputError.
  void ReadRenamed(const std::string& key, const std::string& old_key, double* value) const;
  // Reads a fixed-length numeric list into a dynamic vector of `expected_size` entries.
  void ReadVector(const std::string& key, int expected_size, Eigen::VectorXd* value) const;
  // Reads one number (every entry takes it) or a list of exactly `expected_size` numbers.
  void ReadNumberOrVector(const std::string& key, int expected_size, Eigen::VectorXd* value) const;
  // Reads a string that must be one of `choices`; the message lists them.
  void ReadChoice(const std::string& key, const std::vector<std::string>& choices,
                  std::string* value) const;

  // Throws InputError naming the first key anywhere in the document that was never read.
  void RequireAllKeysUsed() const;

 private:
  struct Shared;
  ConfigNode(std::shared_ptr<Shared> shared, std::unique_ptr<YAML::Node> node, std::string path);
  YAML::Node Get(const std::string& key) const;  // marks the key used
  std::vector<double> ReadNumbers(const std::string& key) const;

  std::shared_ptr<Shared> shared_;
  std::unique_ptr<YAML::Node> node_;
  std::string path_;
};

// Formats a vector as a YAML flow list with round-trip precision: "[1, -0.5, 2]".
std::string YamlList(const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace sloshdock
