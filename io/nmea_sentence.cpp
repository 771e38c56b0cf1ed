#include "io/nmea_sentence.hpp"

namespace georeg::io {
namespace {

bool is_start(char c) { return c == '$' || c == '!'; }
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
bool is_upper_alnum(char c) { return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;  // the standard says upper case; some write lower
  return -1;
}

std::string_view trim_right(std::string_view s) {
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Standard address: two-letter talker + three-letter type ("GPGGA"). Proprietary: 'P' + a
// manufacturer code and message id of any length ("PMTK010", "PSRFEPE", "PASHR").
bool split_address(std::string_view address, NmeaSentence& out) {
  if (address.size() >= 2 && address[0] == 'P') {
    for (char c : address.substr(1)) {
      if (!is_upper_alnum(c)) return false;
    }
    out.proprietary = true;
    out.type = address.substr(1);
    return true;
  }
  if (address.size() != 5) return false;
  for (std::size_t i = 0; i < 5; ++i) {
    const char c = address[i];
    if (c < 'A' || c > 'Z') return false;  // talkers are letters, so fragments like "11" fail here
  }
  out.talker = address.substr(0, 2);
  out.type = address.substr(2);
  return true;
}

}  // namespace

void split_nmea_candidates(std::string_view line, std::vector<NmeaCandidate>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size() && !is_start(line[i])) ++i;
  while (i < line.size()) {
    std::size_t j = i + 1;
    while (j < line.size() && !is_start(line[j])) ++j;
    out.push_back({trim_right(line.substr(i, j - i)), j < line.size()});
    i = j;
  }
}

std::uint8_t nmea_checksum(std::string_view body) {
  std::uint8_t x = 0;
  for (char c : body) x ^= static_cast<std::uint8_t>(c);
  return x;
}

NmeaSentenceFault parse_nmea_sentence(const NmeaCandidate& candidate, NmeaSentence& out) {
  out = NmeaSentence{};
  std::string_view body = candidate.text.substr(1);
  const std::size_t star = body.find('*');
  std::string_view checksum_text;
  if (star != std::string_view::npos) {
    checksum_text = body.substr(star + 1);
    body = body.substr(0, star);
  }
  for (char c : body) {
    // Printable ASCII only: NUL runs after a cold boot and binary noise are never part of NMEA.
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) {
      return NmeaSentenceFault::bad_character;
    }
  }
  if (star == std::string_view::npos) {
    // No "*hh": a sentence cut by another one is certainly incomplete; at the line end it may be a
    // receiver that simply omits the optional checksum.
    if (candidate.interrupted) return NmeaSentenceFault::interrupted;
  } else {
    if (checksum_text.size() != 2) return NmeaSentenceFault::bad_checksum_syntax;
    const int hi = hex_value(checksum_text[0]);
    const int lo = hex_value(checksum_text[1]);
    if (hi < 0 || lo < 0) return NmeaSentenceFault::bad_checksum_syntax;
    if (static_cast<std::uint8_t>(hi * 16 + lo) != nmea_checksum(body)) return NmeaSentenceFault::bad_checksum;
    out.has_checksum = true;
  }
  const std::size_t comma = body.find(',');
  if (!split_address(body.substr(0, comma), out)) return NmeaSentenceFault::bad_address;
  if (comma != std::string_view::npos) {
    std::string_view rest = body.substr(comma + 1);
    while (true) {
      const std::size_t next = rest.find(',');
      out.fields.push_back(rest.substr(0, next));
      if (next == std::string_view::npos) break;
      rest.remove_prefix(next + 1);
    }
  }
  return NmeaSentenceFault::none;
}

std::string_view unwrap_android_nmea(std::string_view line, bool& wrapped) {
  wrapped = false;
  constexpr std::string_view prefix = "NMEA,";
  if (line.substr(0, prefix.size()) != prefix) return line;
  std::string_view inner = trim_right(line.substr(prefix.size()));
  // The host time stamp follows the checksum after one comma; only strip it when it is digits, so
  // a sentence without checksum keeps its last field.
  const std::size_t comma = inner.rfind(',');
  const std::size_t star = inner.rfind('*');
  if (comma != std::string_view::npos && star != std::string_view::npos && comma > star) {
    const std::string_view stamp = inner.substr(comma + 1);
    bool digits = !stamp.empty();
    for (char c : stamp) digits = digits && c >= '0' && c <= '9';
    if (digits) inner = inner.substr(0, comma);
  }
  wrapped = true;
  return inner;
}

const char* to_string(NmeaSentenceFault fault) {
  switch (fault) {
    case NmeaSentenceFault::none: return "ok";
    case NmeaSentenceFault::interrupted: return "sentence cut off by another sentence";
    case NmeaSentenceFault::bad_character: return "non-printable byte in sentence";
    case NmeaSentenceFault::bad_checksum_syntax: return "checksum is not '*' + two hex digits";
    case NmeaSentenceFault::bad_checksum: return "wrong checksum";
    case NmeaSentenceFault::bad_address: return "bad address field (expected talker+type or P...)";
  }
  return "unknown fault";
}

}  // namespace georeg::io
