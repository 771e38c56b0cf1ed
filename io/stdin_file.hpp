#pragma once
// Standard input as a file, for readers that take a path: `georeg sensors inspect - --format nmea`
// copies what arrives on stdin into a temporary file, removed again at scope exit. The format
// must be given, since a stream has no extension.

#include <string>

namespace georeg::io {

class StdinFile {
 public:
  /// Reads all of standard input; throws InputError ("<stdin>") when it cannot be stored.
  StdinFile();
  ~StdinFile();
  StdinFile(const StdinFile&) = delete;
  StdinFile& operator=(const StdinFile&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace georeg::io
