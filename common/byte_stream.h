#pragma once

// Native-byte-order writing and reading of trivially copyable values and
// length-prefixed strings: the binary messages between the processes of
// one job (sim/episode_codec, mpi/mpi_runs), which all run on the same
// architecture. Values are copied bit for bit.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace avoidlab {

class ByteWriter {
 public:
  explicit ByteWriter(std::string& out) : out_(out) {}
  template <typename T>
  ByteWriter& Put(T value) {
    static_assert(std::is_trivially_copyable_v<T>);
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out_.append(bytes, sizeof(T));
    return *this;
  }
  ByteWriter& Size(std::size_t n) { return Put(static_cast<std::uint64_t>(n)); }
  ByteWriter& Text(std::string_view s) {
    Size(s.size());
    out_.append(s);
    return *this;
  }

 private:
  std::string& out_;
};

// Every read returns false, and consumes nothing more, when the input is
// too short.
class ByteReader {
 public:
  explicit ByteReader(std::string_view in) : in_(in) {}
  template <typename T>
  bool Get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (in_.size() < sizeof(T)) return false;
    std::memcpy(&value, in_.data(), sizeof(T));
    in_.remove_prefix(sizeof(T));
    return true;
  }
  // A count of items of at least `item_bytes` each, which must fit in what
  // is left (a corrupt count cannot allocate more than the input).
  bool Size(std::size_t& n, std::size_t item_bytes) {
    std::uint64_t v = 0;
    if (!Get(v) || v > in_.size() / item_bytes) return false;
    n = static_cast<std::size_t>(v);
    return true;
  }
  bool Text(std::string& s) {
    std::size_t n = 0;
    if (!Size(n, 1)) return false;
    s.assign(in_.data(), n);
    in_.remove_prefix(n);
    return true;
  }
  std::string_view rest() const { return in_; }

 private:
  std::string_view in_;
};

}  // namespace avoidlab
