#pragma once
// Whole-file reading and atomic whole-file writing: readers parse one in-memory buffer (fast, and
// every bounds check is against the real file size); writers build the bytes, then commit them.

#include <string>
#include <string_view>

namespace georeg::io {

/// The file's bytes. Throws InputError naming `path` if it is missing, not a regular file,
/// unreadable, or empty ("file is empty, expected <expected>").
std::string read_file_bytes(const std::string& path, const char* expected);

/// Throws InputError naming `name` ("file is empty, expected <expected>") if `bytes` is empty: the
/// in-memory readers (read_pcd_bytes, ...) refuse an empty buffer exactly as read_file_bytes
/// refuses an empty file.
void require_non_empty(std::string_view bytes, const std::string& name, const char* expected);

/// Writes `bytes` through AtomicFile: either the whole file appears or none (InputError on failure).
void write_file_bytes(const std::string& path, const std::string& bytes);

}  // namespace georeg::io
