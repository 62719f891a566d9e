#include "sloshdock/rl/io/checkpoint.h"

#include <fstream>
#include <sstream>

#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"

namespace sloshdock::rl {

namespace {

std::string ShapeText(c10::IntArrayRef shape) {
  std::ostringstream out;
  out << '[';
  for (std::size_t i = 0; i < shape.size(); ++i) out << (i ? ", " : "") << shape[i];
  out << ']';
  return out.str();
}

// torch's messages carry a C++ backtrace; the first line is the useful part.
std::string FirstLine(const std::string& text) {
  const std::size_t end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end);
}

}  // namespace

CheckpointWriter::CheckpointWriter(const std::string& format) { PutText("format", format); }

void CheckpointWriter::PutTensor(const std::string& name, const torch::Tensor& tensor) {
  archive_.write(name, tensor.detach().contiguous());
}

void CheckpointWriter::PutText(const std::string& name, const std::string& text) {
  archive_.write(name, c10::IValue(text));
}

void CheckpointWriter::Save(const std::string& path) {
  // Serialised in memory, then written atomically: a failed write (a full disk) leaves the
  // previous file in place and is an InputError naming the file, as is a failed serialisation.
  std::ostringstream bytes;
  try {
    archive_.save_to(bytes);
  } catch (const c10::Error& e) {
    throw InputError("cannot serialise output file '" + path + "' (" + FirstLine(e.what_without_backtrace()) + ")");
  }
  WriteFileAtomically(path, bytes.str());
}

CheckpointReader::CheckpointReader(const std::string& path, const std::string& format,
                                   const std::string& what)
    : path_(path), what_(what) {
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw InputError(what + " '" + path + "' cannot be opened (missing or unreadable)");
  probe.close();
  try {
    archive_.load_from(path);
  } catch (const c10::Error& e) {
    throw InputError(what + " '" + path + "' is truncated or corrupt (" +
                     FirstLine(e.what_without_backtrace()) + ")");
  } catch (const std::exception& e) {
    throw InputError(what + " '" + path + "' is truncated or corrupt (" + FirstLine(e.what()) +
                     ")");
  }
  const std::string found = GetText("format");
  if (found != format) {
    throw InputError(what + " '" + path + "' has format '" + found + "', expected '" + format +
                     "'");
  }
}

bool CheckpointReader::HasTensor(const std::string& name) const {
  torch::Tensor t;
  try {
    return archive_.try_read(name, t);
  } catch (const c10::Error&) {
    return false;
  }
}

torch::Tensor CheckpointReader::GetTensorAnyShape(const std::string& name) const {
  torch::Tensor t;
  bool found = false;
  try {
    found = archive_.try_read(name, t);
  } catch (const c10::Error& e) {
    throw InputError(what_ + " '" + path_ + "': entry '" + name + "' is corrupt (" +
                     FirstLine(e.what_without_backtrace()) + ")");
  }
  if (!found || !t.defined()) {
    throw InputError(what_ + " '" + path_ + "' has no entry '" + name + "'");
  }
  return t;
}

torch::Tensor CheckpointReader::GetTensor(const std::string& name,
                                          const std::vector<std::int64_t>& shape,
                                          const std::string& meaning) const {
  torch::Tensor t = GetTensorAnyShape(name);
  if (t.sizes() != c10::IntArrayRef(shape) || t.scalar_type() != torch::kFloat) {
    throw InputError(what_ + " '" + path_ + "' does not match the configuration: " + meaning +
                     " ('" + name + "') have shape " + ShapeText(t.sizes()) + ", expected " +
                     ShapeText(shape));
  }
  return t;
}

std::string CheckpointReader::GetText(const std::string& name) const {
  c10::IValue value;
  bool found = false;
  try {
    found = archive_.try_read(name, value);
  } catch (const c10::Error& e) {
    throw InputError(what_ + " '" + path_ + "': entry '" + name + "' is corrupt (" +
                     FirstLine(e.what_without_backtrace()) + ")");
  }
  if (!found || !value.isString()) {
    throw InputError(what_ + " '" + path_ + "' has no text entry '" + name +
                     "' (not a sloshdock file?)");
  }
  return value.toStringRef();
}

}  // namespace sloshdock::rl
