// Named arrays: how the stages below io/ hand their restart state to the checkpoint writer without
// knowing about files. io/checkpoint writes a Blob into an HDF5 group and reads it back exactly.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gouge/core/error.hpp"

namespace gouge {

struct Blob {
  std::map<std::string, std::vector<double>> doubles;
  std::map<std::string, std::vector<std::int64_t>> ints;

  const std::vector<double>& get_doubles(const std::string& name) const {
    const auto it = doubles.find(name);
    if (it == doubles.end()) fail("checkpoint: missing array '{}'", name);
    return it->second;
  }
  const std::vector<std::int64_t>& get_ints(const std::string& name) const {
    const auto it = ints.find(name);
    if (it == ints.end()) fail("checkpoint: missing array '{}'", name);
    return it->second;
  }
  double get_double(const std::string& name) const { return get_doubles(name).at(0); }
  std::int64_t get_int(const std::string& name) const { return get_ints(name).at(0); }
};

}  // namespace gouge
