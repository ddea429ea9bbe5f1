// Packing values into the byte buffers that travel between ranks (distributed/communicator.h):
// trivially copyable values, arrays of them and strings, in the order they are written.
#pragma once

#include "common/error.h"

#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace evomesh::distributed {

class ByteWriter {
public:
  explicit ByteWriter(std::vector<char>& out) : out_(out) {}
  template <class T>
  void put(const T& value) {
    put_array(&value, 1);
  }
  template <class T>
  void put_array(const T* values, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    append(values, n * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    append(s.data(), s.size());
  }

private:
  void append(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = out_.size();
    out_.resize(at + n);
    std::memcpy(out_.data() + at, p, n);
  }
  std::vector<char>& out_;
};

class ByteReader {
public:
  explicit ByteReader(const std::vector<char>& in) : in_(in) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    take(&value, sizeof(T));
    return value;
  }
  template <class T>
  void get_array(T* values, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    take(values, n * sizeof(T));
  }
  std::string get_string() {
    const std::uint64_t n = get<std::uint64_t>();
    EVOMESH_ASSERT_MSG(n <= in_.size() - at_, "a truncated message between ranks");
    std::string s(in_.begin() + static_cast<std::ptrdiff_t>(at_), in_.begin() + static_cast<std::ptrdiff_t>(at_ + n));
    at_ += n;
    return s;
  }
  bool done() const { return at_ == in_.size(); }

private:
  void take(void* to, std::size_t n) {
    EVOMESH_ASSERT_MSG(n <= in_.size() - at_, "a truncated message between ranks");
    if (n > 0) std::memcpy(to, in_.data() + at_, n);
    at_ += n;
  }
  const std::vector<char>& in_;
  std::size_t at_ = 0;
};

}  // namespace evomesh::distributed
