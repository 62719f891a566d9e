#include "sloshdock/common/config_node.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <mutex>

#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock {

// Everything the nodes of one document share: the document, its origin and the keys read.
struct ConfigNode::Shared {
  YAML::Node root;
  std::string origin;
  std::set<std::string> used_paths;
};

namespace {

std::string JoinPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// Recursively finds the first map key whose path was never read. A key that is a list or a map
// (YAML allows them; no config has one) is refused with InputError.
bool FindUnused(const YAML::Node& node, const std::string& path, const std::string& origin,
                const std::set<std::string>& used, std::string* unused) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      if (entry.first.IsMap() || entry.first.IsSequence()) {
        throw InputError(origin + ": a key of " + (path.empty() ? std::string("the top level") : "'" + path + "'") +
                         " is a " + (entry.first.IsMap() ? "map" : "list") + ": keys must be names");
      }
      const std::string key_path = JoinPath(path, entry.first.as<std::string>());
      if (!used.count(key_path)) {
        *unused = key_path;
        return true;
      }
      if (FindUnused(entry.second, key_path, origin, used, unused)) return true;
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (FindUnused(node[i], path + "[" + std::to_string(i) + "]", origin, used, unused)) return true;
    }
  }
  return false;
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<Shared> shared, std::unique_ptr<YAML::Node> node,
                       std::string path)
    : shared_(std::move(shared)), node_(std::move(node)), path_(std::move(path)) {}

ConfigNode::ConfigNode(const ConfigNode& other)
    : shared_(other.shared_),
      node_(std::make_unique<YAML::Node>(*other.node_)),
      path_(other.path_) {}

ConfigNode& ConfigNode::operator=(const ConfigNode& other) {
  shared_ = other.shared_;
  node_ = std::make_unique<YAML::Node>(*other.node_);
  path_ = other.path_;
  return *this;
}

ConfigNode::~ConfigNode() = default;

ConfigNode ConfigNode::Parse(const std::string& text, const std::string& origin) {
  auto shared = std::make_shared<Shared>();
  shared->origin = origin;
  try {
    shared->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ": not valid YAML: " + e.what());
  }
  if (shared->root.IsNull()) shared->root = YAML::Node(YAML::NodeType::Map);
  if (!shared->root.IsMap()) throw InputError(origin + ": the top level must be a map of keys");
  auto node = std::make_unique<YAML::Node>(shared->root);
  return ConfigNode(shared, std::move(node), "");
}

ConfigNode ConfigNode::LoadFile(const std::string& path) {
  return Parse(ReadTextFile(path, "config file"), path);
}

std::string ConfigNode::PathOf(const std::string& key) const { return JoinPath(path_, key); }

bool ConfigNode::Has(const std::string& key) const {
  return node_->IsMap() && (*node_)[key].IsDefined() && !(*node_)[key].IsNull();
}

YAML::Node ConfigNode::Get(const std::string& key) const {
  shared_->used_paths.insert(PathOf(key));
  return (*node_)[key];
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  if (!Has(key)) throw InputError("field '" + PathOf(key) + "' is missing: a map is required");
  YAML::Node child = Get(key);
  if (!child.IsMap()) throw InputError("field '" + PathOf(key) + "' must be a map of keys");
  return ConfigNode(shared_, std::make_unique<YAML::Node>(child), PathOf(key));
}

std::vector<ConfigNode> ConfigNode::Sequence(const std::string& key) const {
  std::vector<ConfigNode> items;
  if (!Has(key)) return items;
  YAML::Node seq = Get(key);
  if (!seq.IsSequence()) throw InputError("field '" + PathOf(key) + "' must be a list");
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const std::string item_path = PathOf(key) + "[" + std::to_string(i) + "]";
    if (!seq[i].IsMap()) throw InputError("field '" + item_path + "' must be a map of keys");
    items.push_back(ConfigNode(shared_, std::make_unique<YAML::Node>(seq[i]), item_path));
  }
  return items;
}

namespace {
double ParseNumber(const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) throw InputError("field '" + path + "' must be a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError("field '" + path + "' = '" + node.Scalar() + "' is not a number");
  }
  RequireFinite(path, value);
  return value;
}
}  // namespace

void ConfigNode::Read(const std::string& key, double* value) const {
  if (!Has(key)) return;
  *value = ParseNumber(Get(key), PathOf(key));
}

void ConfigNode::ReadRenamed(const std::string& key, const std::string& old_key, double* value) const {
  if (!Has(old_key)) {
    Read(key, value);
    return;
  }
  if (Has(key)) {
    throw InputError(shared_->origin + ": field '" + PathOf(old_key) + "' is the old name of '" +
                     PathOf(key) + "'; give only '" + PathOf(key) + "'");
  }
  Read(old_key, value);
  static std::mutex mutex;
  static std::set<std::string> noticed;
  const std::lock_guard<std::mutex> lock(mutex);
  if (noticed.insert(shared_->origin + "\n" + PathOf(old_key)).second) {
    std::fprintf(stderr, "sloshdock: %s: '%s' is deprecated, read as '%s' (the same value and unit); rename it\n",
                 shared_->origin.c_str(), PathOf(old_key).c_str(), PathOf(key).c_str());
  }
}

void ConfigNode::Read(const std::string& key, int* value) const {
  if (!Has(key)) return;
  const double number = ParseNumber(Get(key), PathOf(key));
  if (number != std::floor(number) || std::fabs(number) > 2e9) {
    ThrowOutOfRange(PathOf(key), number, "an integer");
  }
  *value = static_cast<int>(number);
}

void ConfigNode::Read(const std::string& key, bool* value) const {
  if (!Has(key)) return;
  const YAML::Node node = Get(key);
  try {
    *value = node.as<bool>();
  } catch (const YAML::Exception&) {
    throw InputError("field '" + PathOf(key) + "' = '" + (node.IsScalar() ? node.Scalar() : "?") +
                     "' is not a boolean: allowed true or false");
  }
}

void ConfigNode::Read(const std::string& key, std::string* value) const {
  if (!Has(key)) return;
  const YAML::Node node = Get(key);
  if (!node.IsScalar()) throw InputError("field '" + PathOf(key) + "' must be a string");
  *value = node.Scalar();
}

std::vector<double> ConfigNode::ReadNumbers(const std::string& key) const {
  const YAML::Node node = Get(key);
  if (!node.IsSequence()) throw InputError("field '" + PathOf(key) + "' must be a list of numbers");
  std::vector<double> numbers;
  for (std::size_t i = 0; i < node.size(); ++i) {
    numbers.push_back(ParseNumber(node[i], PathOf(key) + "[" + std::to_string(i) + "]"));
  }
  return numbers;
}

void ConfigNode::Read(const std::string& key, Eigen::Vector3d* value) const {
  if (!Has(key)) return;
  const std::vector<double> numbers = ReadNumbers(key);
  if (numbers.size() != 3) {
    throw InputError("field '" + PathOf(key) + "' has " + std::to_string(numbers.size()) +
                     " entries: allowed exactly 3");
  }
  *value = Eigen::Vector3d(numbers[0], numbers[1], numbers[2]);
}

void ConfigNode::Read(const std::string& key, std::vector<double>* value) const {
  if (!Has(key)) return;
  *value = ReadNumbers(key);
}

void ConfigNode::ReadVector(const std::string& key, int expected_size,
                            Eigen::VectorXd* value) const {
  if (!Has(key)) return;
  const std::vector<double> numbers = ReadNumbers(key);
  if (static_cast<int>(numbers.size()) != expected_size) {
    throw InputError("field '" + PathOf(key) + "' has " + std::to_string(numbers.size()) +
                     " entries: allowed exactly " + std::to_string(expected_size));
  }
  *value = Eigen::Map<const Eigen::VectorXd>(numbers.data(), expected_size);
}

void ConfigNode::ReadNumberOrVector(const std::string& key, int expected_size,
                                    Eigen::VectorXd* value) const {
  if (!Has(key)) return;
  if (Get(key).IsScalar()) {
    *value = Eigen::VectorXd::Constant(expected_size, ParseNumber(Get(key), PathOf(key)));
    return;
  }
  ReadVector(key, expected_size, value);
}

void ConfigNode::ReadChoice(const std::string& key, const std::vector<std::string>& choices,
                            std::string* value) const {
  if (!Has(key)) return;
  std::string text;
  Read(key, &text);
  for (const auto& choice : choices) {
    if (text == choice) {
      *value = text;
      return;
    }
  }
  std::string allowed;
  for (const auto& choice : choices) allowed += (allowed.empty() ? "" : ", ") + choice;
  throw InputError("field '" + PathOf(key) + "' = '" + text + "' is not allowed: allowed " +
                   allowed);
}

void ConfigNode::RequireAllKeysUsed() const {
  std::string unused;
  if (FindUnused(shared_->root, "", shared_->origin, shared_->used_paths, &unused)) {
    throw InputError(shared_->origin + ": unknown key '" + unused + "'");
  }
}

std::string YamlList(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + FormatNumber(v[i]);
  return out + "]";
}

}  // namespace sloshdock
