// Saving and restoring a flat-parameter network with its Adam state (internal, torch).
#pragma once

#include <string>

#include "sloshdock/rl/io/checkpoint.h"
#include "sloshdock/rl/nets/flat_optimizer.h"

namespace sloshdock::rl {

// Stores `parameters` as "<name>", and the optimiser's moments and step count.
void SaveNetwork(CheckpointWriter& writer, const std::string& name, const torch::Tensor& parameters,
                 FlatAdam* optimizer);
// Restores them in place; InputError when the stored network has another size (`layout`
// describes the expected network in the message).
void LoadNetwork(const CheckpointReader& reader, const std::string& name,
                 const std::string& layout, torch::Tensor& parameters, FlatAdam* optimizer);

}  // namespace sloshdock::rl
