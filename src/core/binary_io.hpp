#pragma once
/// Raw binary read/write of trivially copyable values and vectors (checkpoints).
///
/// Reading never trusts a stored length: a vector longer than the bytes left in the stream is
/// reported as a corrupt checkpoint before anything is allocated.
#include <cstdint>
#include <istream>
#include <ostream>
#include <type_traits>
#include <vector>

#include "core/error.hpp"

namespace pebsim::binary {

template <typename T>
void write(std::ostream& os, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  os.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
void write(std::ostream& os, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  write(os, static_cast<std::uint64_t>(v.size()));
  os.write(reinterpret_cast<const char*>(v.data()),
           static_cast<std::streamsize>(v.size() * sizeof(T)));
}

/// Bytes left to read in `is` (a seekable stream); -1 when the stream cannot tell.
inline std::int64_t bytes_left(std::istream& is) {
  const auto here = is.tellg();
  if (here < 0) return -1;
  is.seekg(0, std::ios::end);
  const auto end = is.tellg();
  is.seekg(here);
  return end < here ? -1 : static_cast<std::int64_t>(end - here);
}

template <typename T>
void read(std::istream& is, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (!is.read(reinterpret_cast<char*>(&v), sizeof(T)))
    fail("checkpoint is corrupt: truncated (a value is cut off)");
}
template <typename T>
void read(std::istream& is, std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::uint64_t n = 0;
  read(is, n);
  const std::int64_t left = bytes_left(is);
  const std::uint64_t limit =
      left >= 0 ? static_cast<std::uint64_t>(left) / sizeof(T) : (std::uint64_t{1} << 32);
  if (n > limit)
    fail("checkpoint is corrupt: an array of {} elements, longer than the {} bytes left", n, left);
  v.resize(n);
  if (n && !is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    fail("checkpoint is corrupt: truncated (an array is cut off)");
}
/// Specialisation for std::vector<bool> is not provided on purpose: use std::vector<std::uint8_t>.

}  // namespace pebsim::binary
