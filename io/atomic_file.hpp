#pragma once
// Writing without half-written results: content goes to "<path>.tmp-<pid>" and is renamed onto
// `path` only by commit(). A writer destroyed without commit() (an exception on the way) removes
// its temporary file, so a failed run leaves nothing behind.

#include <fstream>
#include <string>

namespace georeg::io {

class AtomicFile {
 public:
  /// Opens the temporary file for binary writing; throws InputError if it cannot be created.
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  /// Flushes, checks the stream and renames onto the final path; throws on any failure.
  void commit();

 private:
  std::string path_;
  std::string tmp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace georeg::io
