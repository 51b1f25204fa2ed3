// Bit-for-bit equality of two arrays of plain values (doubles, Vec3, Quat, Contact): the
// check of the tests that compare two code paths meant to give the very same bits.
#pragma once

#include <cstring>
#include <vector>

namespace gouge::testing {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

} // namespace gouge::testing
