// Binary archives for SaveState()/LoadState() of tasks and controllers: a tag, then raw values
// appended in order and read back in the same order, so a restored state is bit-identical.
//
// StateWriter appends to a std::string; StateReader reads from one and throws InputError naming
// the archive's tag and the value when the text ends early, the tag differs, a size does not
// match or bytes are left over (a corrupt or foreign state string).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "sloshdock/common/error.h"

namespace sloshdock {

class StateWriter {
 public:
  explicit StateWriter(const std::string& tag) { String(tag); }

  // Trivially copyable scalars (double, int, bool, std::uint64_t, enums).
  template <class T>
  void Value(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "StateWriter::Value needs a trivially copyable type");
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  // Fixed or dynamic Eigen matrices (the size goes first).
  template <class Derived>
  void Matrix(const Eigen::MatrixBase<Derived>& m) {
    Value<std::int64_t>(m.rows());
    Value<std::int64_t>(m.cols());
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      for (Eigen::Index i = 0; i < m.rows(); ++i) Value<double>(m(i, j));
    }
  }
  void Quaternion(const Eigen::Quaterniond& q) { Matrix(q.coeffs()); }
  // A std::vector of Eigen matrices (the count goes first).
  template <class M>
  void Matrices(const std::vector<M>& list) {
    Value<std::int64_t>(static_cast<std::int64_t>(list.size()));
    for (const M& m : list) Matrix(m);
  }
  void String(const std::string& text) {
    Value<std::int64_t>(static_cast<std::int64_t>(text.size()));
    bytes_.append(text);
  }

  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class StateReader {
 public:
  // Throws InputError when `bytes` does not start with `tag`.
  StateReader(const std::string& bytes, const std::string& tag) : bytes_(bytes), tag_(tag) {
    if (String("tag") != tag) Fail("wrong tag");
  }

  template <class T>
  T Value(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>, "StateReader::Value needs a trivially copyable type");
    if (bytes_.size() - position_ < sizeof(T)) Fail(std::string("ends before ") + what);
    T value;
    std::memcpy(&value, bytes_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return value;
  }
  // Reads into a matrix of the stored size; a fixed-size matrix must match it.
  template <class Derived>
  void Matrix(const char* what, Eigen::PlainObjectBase<Derived>* m) {
    const auto rows = Value<std::int64_t>(what);
    const auto cols = Value<std::int64_t>(what);
    if (rows < 0 || cols < 0 || rows * cols > static_cast<std::int64_t>(bytes_.size())) {
      Fail(std::string("bad size of ") + what);
    }
    if ((Derived::RowsAtCompileTime != Eigen::Dynamic && rows != Derived::RowsAtCompileTime) ||
        (Derived::ColsAtCompileTime != Eigen::Dynamic && cols != Derived::ColsAtCompileTime)) {
      Fail(std::string("wrong size of ") + what);
    }
    m->resize(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j) {
      for (Eigen::Index i = 0; i < rows; ++i) (*m)(i, j) = Value<double>(what);
    }
  }
  // Reads a vector written by StateWriter::Matrices (resized to the stored count).
  template <class M>
  void Matrices(const char* what, std::vector<M>* list) {
    const auto count = Value<std::int64_t>(what);
    if (count < 0 || count > static_cast<std::int64_t>(bytes_.size())) {
      Fail(std::string("bad count of ") + what);
    }
    list->resize(static_cast<std::size_t>(count));
    for (M& m : *list) Matrix(what, &m);
  }
  Eigen::Quaterniond Quaternion(const char* what) {
    Eigen::Vector4d c;
    Matrix(what, &c);
    Eigen::Quaterniond q;
    q.coeffs() = c;
    return q;
  }
  std::string String(const char* what) {
    const auto size = Value<std::int64_t>(what);
    if (size < 0 || static_cast<std::size_t>(size) > bytes_.size() - position_) {
      Fail(std::string("bad length of ") + what);
    }
    std::string text = bytes_.substr(position_, static_cast<std::size_t>(size));
    position_ += static_cast<std::size_t>(size);
    return text;
  }
  // Throws InputError when bytes are left over.
  void Finish() {
    if (position_ != bytes_.size()) Fail("has trailing bytes");
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError("saved state of '" + tag_ + "' is corrupt or foreign (" + what + ")");
  }

 private:
  const std::string& bytes_;
  std::string tag_;
  std::size_t position_ = 0;
};

}  // namespace sloshdock
