#include "io/atomic_file.hpp"

#include "io/error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <unistd.h>

namespace georeg::io {

namespace {
/// The operating system's reason for the last failure ("No such file or directory"), or a
/// generic one when the stream library left errno unset.
std::string os_reason() { return errno != 0 ? std::strerror(errno) : "I/O error (disk full?)"; }
}  // namespace

AtomicFile::AtomicFile(const std::string& path)
    : path_(path), tmp_path_(path + ".tmp-" + std::to_string(::getpid())) {
  errno = 0;
  out_.open(tmp_path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(path_, "", "cannot create file for writing: " + os_reason());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_path_.c_str());
  }
}

void AtomicFile::commit() {
  errno = 0;
  out_.flush();
  if (!out_) throw InputError(path_, "", "write failed: " + os_reason());
  out_.close();
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    throw InputError(path_, "", "cannot rename temporary file onto the output path: " + os_reason());
  }
  committed_ = true;
}

}  // namespace georeg::io
