#pragma once
// Numbers as text for the data files (VTK, extended XYZ, dump local): the shortest text that
// reads back to the same double (std::to_chars), and integers.
#include <array>
#include <charconv>
#include <string>

namespace fragsim {

/// Appends the shortest round-trip text of v.
inline void put_number(std::string& out, double v) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), res.ptr);
}

/// Appends the decimal text of an integer.
template <class Int>
void put_integer(std::string& out, Int v) {
  std::array<char, 24> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), res.ptr);
}

}  // namespace fragsim
