#pragma once
// NMEA 0183 sentence tokenising: cutting sentences out of a raw line, verifying the checksum and
// splitting the address and fields. No field is interpreted here (nmea_field.hpp does that), so a
// fuzzer or another reader can reuse the cutting rules alone.

#include <cstdint>
#include <string_view>
#include <vector>

namespace georeg::io {

/// A piece of a line that starts at a '$' or '!' and runs to the next '$'/'!' or the line end.
/// Real captures interleave sentences when two writers collide on one port: the inner '$' starts
/// a new sentence and whatever was before it is a cut-off fragment.
struct NmeaCandidate {
  std::string_view text;     ///< from the start character, trailing whitespace removed
  bool interrupted = false;  ///< ended by another sentence's start character, not by the line end
};

/// Appends the candidates of `line` to `out` (cleared first). Bytes before the first '$'/'!'
/// (leading whitespace, junk) are not part of any candidate.
void split_nmea_candidates(std::string_view line, std::vector<NmeaCandidate>& out);

/// XOR of all bytes of `body` (the characters between the start character and '*').
std::uint8_t nmea_checksum(std::string_view body);

/// Why a candidate is not a usable sentence; `none` means it is one.
enum class NmeaSentenceFault {
  none,
  interrupted,      ///< cut off by another sentence before its "*hh" (packet collision, truncation)
  bad_character,    ///< a NUL or other non-printable byte inside the sentence
  bad_checksum_syntax,  ///< '*' not followed by exactly two hex digits (and nothing else)
  bad_checksum,     ///< "*hh" present and not equal to the XOR of the body
  bad_address,      ///< address field is neither TTSSS (talker + type) nor a proprietary Pxxx
};

/// One sentence, as views into the caller's buffer (valid while it lives).
struct NmeaSentence {
  std::string_view talker;   ///< "GP", "GN", "GB", "BD", "IN", ...; empty for proprietary sentences
  std::string_view type;     ///< "GGA", "RMC", ...; for proprietary sentences the address after 'P'
  bool proprietary = false;  ///< address starts with 'P' ($PMTK, $PSRF, $PASHR, ...)
  bool has_checksum = false; ///< "*hh" was present (and, when fault is none, correct)
  std::vector<std::string_view> fields;  ///< the fields after the address, empty fields kept
};

/// Checks and splits one candidate; `out` is filled only as far as the checks got.
NmeaSentenceFault parse_nmea_sentence(const NmeaCandidate& candidate, NmeaSentence& out);

/// Android's GnssLogger writes every sentence as `NMEA,<sentence>,<unix ms>`; returns the inner
/// sentence and sets `wrapped`, or returns `line` unchanged (wrapped = false) for any other line.
std::string_view unwrap_android_nmea(std::string_view line, bool& wrapped);

/// Short human-readable reason for a fault ("bad checksum", ...), for warnings.
const char* to_string(NmeaSentenceFault fault);

}  // namespace georeg::io
