#pragma once
// The options convention: every options struct checks itself with `void validate() const`, which
// throws std::invalid_argument naming the bad field and the rule it breaks ("voxel_size must be
// > 0 [m]"). A struct that holds another checks it with validate_as("member", member), and an
// algorithm checks its options with validate_as("StructName", options), so a message carries the
// whole path of the field ("CoarseOptions.matching.ratio must be in (0, 1]").

#include <stdexcept>
#include <string>

namespace georeg {

template <class Options>
void validate_as(const std::string& path, const Options& options) {
  try {
    options.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + "." + e.what());
  }
}

}  // namespace georeg
