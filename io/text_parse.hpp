#pragma once
// Text parsing on a whole-file buffer: numbered lines, token splitting, and std::from_chars /
// std::to_chars numbers (locale-independent, no iostreams per token, exact round trips).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace georeg::io {

/// Walks the lines of a buffer; a trailing '\r' is stripped (CRLF files), the last line may lack '\n'.
class LineReader {
 public:
  explicit LineReader(std::string_view text, std::size_t first_line_number = 1)
      : text_(text), next_number_(first_line_number) {}

  /// The next line; false at the end of the buffer.
  bool next(std::string_view& line);
  /// 1-based number of the line last returned by next().
  std::size_t line_number() const { return next_number_ - 1; }
  /// Byte offset just past the line last returned (where a binary payload starts).
  std::size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t next_number_;
};

/// Splits a line at spaces and tabs (and commas if `commas`), dropping empty tokens; `out` is reused.
void split_tokens(std::string_view line, std::vector<std::string_view>& out, bool commas = false);

/// Splits a CSV line at commas keeping empty fields in place (their position is the column), each
/// trimmed of surrounding spaces and tabs; `out` is reused.
void split_fields(std::string_view line, std::vector<std::string_view>& out);

/// Parses the whole token as a double ("nan", "inf", a leading '+' accepted); false otherwise.
bool parse_double(std::string_view token, double& value);
/// Parses the whole token as a non-negative integer; false on junk or overflow.
bool parse_uint64(std::string_view token, std::uint64_t& value);

/// Shortest decimal text that reads back to exactly this value.
void append_number(std::string& out, double value);
void append_number(std::string& out, float value);
void append_number(std::string& out, std::int64_t value);

/// A token for an error message: quoted, at most 40 characters, non-printable bytes as '?'.
std::string quoted(std::string_view token);

/// ASCII case-insensitive equality.
bool iequals(std::string_view a, std::string_view b);

/// Lines in a buffer (an upper bound on records, for allocation).
std::size_t count_lines(std::string_view text);

}  // namespace georeg::io
