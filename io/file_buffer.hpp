#pragma once
// Whole-file reading and atomic whole-file writing: readers parse one in-memory buffer (fast, and
// every bounds check is against the real file size); writers build the bytes, then commit them.

#include <string>

namespace georeg::io {

/// The file's bytes. Throws InputError naming `path` if it is missing, not a regular file,
/// unreadable, or empty ("file is empty, expected <expected>").
std::string read_file_bytes(const std::string& path, const char* expected);

/// Writes `bytes` through AtomicFile: either the whole file appears or none (InputError on failure).
void write_file_bytes(const std::string& path, const std::string& bytes);

}  // namespace georeg::io
