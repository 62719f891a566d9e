#include "sloshdock/rl/io/flat_checkpoint.h"

#include "sloshdock/common/error.h"

namespace sloshdock::rl {

void SaveNetwork(CheckpointWriter& writer, const std::string& name, const torch::Tensor& parameters,
                 FlatAdam* optimizer) {
  writer.PutTensor(name, parameters);
  if (optimizer != nullptr) {
    writer.PutTensor(name + ".adam_m", optimizer->first_moment());
    writer.PutTensor(name + ".adam_v", optimizer->second_moment());
    writer.PutText(name + ".adam_steps", std::to_string(optimizer->steps()));
  }
}

void LoadNetwork(const CheckpointReader& reader, const std::string& name,
                 const std::string& layout, torch::Tensor& parameters, FlatAdam* optimizer) {
  const std::vector<std::int64_t> shape = {parameters.numel()};
  const std::string meaning = name + " parameters of a " + layout + " network";
  torch::NoGradGuard no_grad;
  parameters.copy_(reader.GetTensor(name, shape, meaning));
  if (optimizer != nullptr) {
    optimizer->first_moment().copy_(reader.GetTensor(name + ".adam_m", shape, meaning));
    optimizer->second_moment().copy_(reader.GetTensor(name + ".adam_v", shape, meaning));
    try {
      optimizer->set_steps(std::stoll(reader.GetText(name + ".adam_steps")));
    } catch (const std::logic_error&) {
      throw InputError("checkpoint '" + reader.path() + "': the optimiser step count of " + name +
                       " is corrupt");
    }
  }
}

}  // namespace sloshdock::rl
