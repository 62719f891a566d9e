// The hidden-layer activation of the agents' networks (torch-free, shared by the libtorch
// networks of training and the portable evaluator of trained policies).
#pragma once

#include <string>

#include "sloshdock/common/error.h"

namespace sloshdock::rl {

enum class Activation { kTanh, kRelu };

// Throws InputError for a name other than "tanh" or "relu".
inline Activation ParseActivation(const std::string& name) {
  if (name == "tanh") return Activation::kTanh;
  if (name == "relu") return Activation::kRelu;
  throw InputError("activation '" + name + "' is unknown; choose one of: tanh, relu");
}

}  // namespace sloshdock::rl
