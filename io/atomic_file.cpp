#include "io/atomic_file.hpp"

#include "io/error.hpp"

#include <cstdio>
#include <unistd.h>

namespace georeg::io {

AtomicFile::AtomicFile(const std::string& path)
    : path_(path), tmp_path_(path + ".tmp-" + std::to_string(::getpid())) {
  out_.open(tmp_path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(path_, "", "cannot create file for writing");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_path_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw InputError(path_, "", "write failed (disk full or I/O error)");
  out_.close();
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    throw InputError(path_, "", "cannot rename temporary file onto the output path");
  }
  committed_ = true;
}

}  // namespace georeg::io
