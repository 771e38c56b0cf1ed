#include "io/json_file.hpp"

#include "io/atomic_file.hpp"

namespace georeg::io {

void write_json_file(const std::string& path, const nlohmann::json& j) {
  AtomicFile file(path);
  file.stream() << j.dump(2) << '\n';
  file.commit();
}

}  // namespace georeg::io
