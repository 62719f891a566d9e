// Checkpoint and policy files: named tensors and texts in torch's archive format, written
// atomically (internal to sloshdock::rl, torch).
//
// Every file starts with a "format" text ("sloshdock-checkpoint-v1", "sloshdock-policy-v1");
// readers check it and the shapes of what they read, so that a truncated, corrupt or
// mismatched file gives an InputError naming the file and the problem, never a crash.
#pragma once

#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include <memory>
#include <string>
#include <vector>

namespace sloshdock::rl {

class CheckpointWriter {
 public:
  explicit CheckpointWriter(const std::string& format);
  void PutTensor(const std::string& name, const torch::Tensor& tensor);
  void PutText(const std::string& name, const std::string& text);
  // Serialises everything and writes it to `path` atomically.
  void Save(const std::string& path);

 private:
  torch::serialize::OutputArchive archive_;
};

class CheckpointReader {
 public:
  // Throws InputError when the file is missing, not a torch archive, or of another format.
  CheckpointReader(const std::string& path, const std::string& format, const std::string& what);
  bool HasTensor(const std::string& name) const;
  // The tensor `name` with exactly `shape`; InputError when it is absent or shaped otherwise
  // (`meaning` explains the entry in the message, e.g. "critic parameters").
  torch::Tensor GetTensor(const std::string& name, const std::vector<std::int64_t>& shape,
                          const std::string& meaning) const;
  // A tensor of any shape (the replay buffer's stored part); InputError when absent.
  torch::Tensor GetTensorAnyShape(const std::string& name) const;
  std::string GetText(const std::string& name) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string what_;
  mutable torch::serialize::InputArchive archive_;
};

}  // namespace sloshdock::rl
