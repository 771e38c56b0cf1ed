#pragma once
// The error raised for bad input files: it names the file, the record and what was expected, so
// the CLI can print it as one `error:` line.

#include <stdexcept>
#include <string>

namespace georeg::io {

class InputError : public std::runtime_error {
 public:
  /// `record` says where in the file ("header line 3", "point 1042", "byte 128"); may be empty.
  InputError(const std::string& file, const std::string& record, const std::string& problem)
      : std::runtime_error(file + (record.empty() ? "" : ": " + record) + ": " + problem),
        file_(file) {}

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace georeg::io
