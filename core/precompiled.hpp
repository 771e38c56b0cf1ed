#pragma once
// The headers nearly every product file includes (Eigen and the standard library), compiled once
// per library into its precompiled header (CMakeLists.txt, georeg_precompile) instead of parsed
// again for each file. Nothing here may depend on a file's own macros.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
