#include "io/nmea.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "io/error.hpp"
#include "io/file_buffer.hpp"
#include "io/nmea_field.hpp"
#include "io/nmea_sentence.hpp"
#include "io/text_parse.hpp"

namespace georeg::io {
namespace {

constexpr double kKnotToMps = 1852.0 / 3600.0;  // international knot, exact
constexpr double kKmhToMps = 1.0 / 3.6;
constexpr double kSameEpochTol_s = 1e-4;  // one time field printed as "12.00" and "12.000"
constexpr double kHalfDay_s = 43200.0;

// Field counts after the address, from the oldest to the newest NMEA version in use: RMC gained
// the mode (2.3) and navigational status (4.1), GSA the system id (4.1), GNS the status (4.1),
// GLL the mode (2.3), VTG the mode (2.3). Outside the range the sentence is garbled.
struct TypeSpec {
  std::string_view type;
  std::size_t min_fields;
  std::size_t max_fields;
};
constexpr TypeSpec kTypes[] = {
    {"GGA", 14, 15}, {"RMC", 11, 13}, {"GNS", 12, 13}, {"GLL", 6, 7},
    {"ZDA", 6, 6},   {"GST", 8, 8},   {"GSA", 17, 18}, {"VTG", 8, 9},
};

const TypeSpec* find_type(std::string_view type) {
  for (const TypeSpec& t : kTypes) {
    if (t.type == type) return &t;
  }
  return nullptr;
}

// Reads fields by index and remembers the first one that failed, so each decoder reads all it
// needs first and commits to the epoch only when the whole sentence decoded.
class FieldReader {
 public:
  explicit FieldReader(const std::vector<std::string_view>& fields) : fields_(fields) {}

  std::string_view raw(std::size_t i) const { return i < fields_.size() ? fields_[i] : std::string_view{}; }

  std::optional<double> decimal(std::size_t i, const char* name) {
    double v = 0.0;
    const NmeaField r = parse_nmea_decimal(raw(i), v);
    return take(r, name, v);
  }
  std::optional<int> uint(std::size_t i, const char* name) {
    int v = 0;
    const NmeaField r = parse_nmea_uint(raw(i), v);
    return take(r, name, v);
  }
  std::optional<double> time_of_day(std::size_t i) {
    double v = 0.0;
    const NmeaField r = parse_nmea_time_of_day(raw(i), v);
    return take(r, "time of day", v);
  }
  /// Latitude at fields i, i+1 and longitude at j, j+1; both or neither.
  bool position(std::size_t i, std::size_t j, std::optional<double>& lat, std::optional<double>& lon) {
    double la = 0.0;
    double lo = 0.0;
    // Decode before take(): the decoded value is passed by value, so it must exist first.
    const NmeaField rla = parse_nmea_latitude(raw(i), raw(i + 1), la);
    const NmeaField rlo = parse_nmea_longitude(raw(j), raw(j + 1), lo);
    lat = take(rla, "latitude", la);
    lon = take(rlo, "longitude", lo);
    if (lat.has_value() != lon.has_value()) fail(NmeaField::bad_number, "latitude/longitude (only one given)");
    return lat.has_value() && lon.has_value();
  }
  /// A one-letter flag from `allowed`; empty gives nullopt.
  std::optional<char> letter(std::size_t i, std::string_view allowed, const char* name) {
    const std::string_view f = raw(i);
    if (f.empty()) return std::nullopt;
    if (f.size() != 1 || allowed.find(f[0]) == std::string_view::npos) {
      fail(NmeaField::bad_number, name);
      return std::nullopt;
    }
    return f[0];
  }
  void fail(NmeaField result, const char* name) {
    if (fault_ == NmeaField::ok) {
      fault_ = result;
      fault_name_ = name;
    }
  }

  bool failed() const { return fault_ != NmeaField::ok; }
  NmeaField fault() const { return fault_; }
  const char* fault_name() const { return fault_name_; }

 private:
  template <class T>
  std::optional<T> take(NmeaField r, const char* name, T v) {
    if (r == NmeaField::ok) return v;
    if (r != NmeaField::empty) fail(r, name);
    return std::nullopt;
  }

  const std::vector<std::string_view>& fields_;
  NmeaField fault_ = NmeaField::ok;
  const char* fault_name_ = "";
};

// Position sources in the order we trust them within one epoch: GGA/GNS also carry height and
// quality, RMC carries validity and velocity, GLL only the position.
enum Rank { kNone = 0, kGll = 1, kRmc = 2, kGga = 3 };

class EpochAssembler {
 public:
  EpochAssembler(const std::string& name, const NmeaReadOptions& options, NmeaReadResult& result)
      : name_(name), options_(options), result_(result), counters_(result.counters) {}

  void warn(std::size_t line, const std::string& reason) {
    if (result_.warnings.size() >= options_.max_warnings) {
      ++counters_.warnings_dropped;
      return;
    }
    result_.warnings.push_back(name_ + ":" + std::to_string(line) + ": " + reason);
  }

  /// Decodes one well-formed sentence of a supported type into the epochs.
  void add(const NmeaSentence& s, std::string_view text, std::size_t line) {
    const TypeSpec* spec = find_type(s.type);
    if (s.fields.size() < spec->min_fields || s.fields.size() > spec->max_fields) {
      ++counters_.bad_field_count;
      warn(line, std::string(s.type) + " with " + std::to_string(s.fields.size()) + " fields, expected " +
                     std::to_string(spec->min_fields) + (spec->min_fields == spec->max_fields
                                                             ? std::string()
                                                             : ".." + std::to_string(spec->max_fields)) +
                     ": " + quoted(text));
      return;
    }
    FieldReader f(s.fields);
    bool applied = false;
    if (s.type == "GGA") applied = gga(f, s, line);
    else if (s.type == "RMC") applied = rmc(f, s, line);
    else if (s.type == "GNS") applied = gns(f, s, line);
    else if (s.type == "GLL") applied = gll(f, s, line);
    else if (s.type == "ZDA") applied = zda(f, line);
    else if (s.type == "GST") applied = gst(f, line);
    else if (s.type == "GSA") applied = gsa(f);
    else if (s.type == "VTG") applied = vtg(f);
    if (f.failed()) {
      (f.fault() == NmeaField::out_of_range ? counters_.out_of_range : counters_.bad_number) += 1;
      warn(line, std::string(f.fault() == NmeaField::out_of_range ? "out-of-range " : "malformed ") +
                     f.fault_name() + " in " + quoted(text));
    } else if (!applied) {
      ++counters_.no_time;
      warn(line, std::string(s.type) + " without a time of day or epoch to attach to: " + quoted(text));
    } else {
      ++counters_.used;
    }
  }

  void finish() { flush(); }

 private:
  // ---- sentence decoders: read everything, then commit; return false when no epoch applies ----

  bool gga(FieldReader& f, const NmeaSentence& s, std::size_t line) {
    const auto tod = f.time_of_day(0);
    std::optional<double> lat, lon;
    f.position(1, 3, lat, lon);
    const auto quality = f.uint(5, "fix quality");
    if (quality && *quality > 9) f.fail(NmeaField::out_of_range, "fix quality");
    const auto sats = f.uint(6, "satellite count");
    const auto hdop = f.decimal(7, "HDOP");
    const auto alt = f.decimal(8, "altitude");
    const auto sep = f.decimal(10, "geoid separation");
    if (f.failed() || !tod) return false;
    enter_epoch(*tod, line);
    set_position(kGga, lat, lon, s.talker);
    if (quality) set_validity(kGga, *quality > 0);
    if (quality) fix_.quality = quality;
    if (sats) fix_.num_sats = sats;
    if (hdop) fix_.hdop = hdop;  // GGA's HDOP wins over GSA's: it belongs to this very solution
    if (alt) fix_.alt_msl_m = alt;
    if (sep) fix_.geoid_sep_m = sep;
    return true;
  }

  bool gns(FieldReader& f, const NmeaSentence& s, std::size_t line) {
    const auto tod = f.time_of_day(0);
    std::optional<double> lat, lon;
    f.position(1, 3, lat, lon);
    const std::string_view modes = f.raw(5);  // one letter per constellation: GPS, GLONASS, ...
    for (char c : modes) {
      if (c < 'A' || c > 'Z') f.fail(NmeaField::bad_number, "mode indicator");
    }
    const auto sats = f.uint(6, "satellite count");
    const auto hdop = f.decimal(7, "HDOP");
    const auto alt = f.decimal(8, "altitude");
    const auto sep = f.decimal(9, "geoid separation");
    if (f.failed() || !tod) return false;
    enter_epoch(*tod, line);
    set_position(kGga, lat, lon, s.talker);
    if (!modes.empty()) {
      // Valid when any constellation contributes ('N' = no fix for that system).
      set_validity(kGga, std::any_of(modes.begin(), modes.end(), [](char c) { return c != 'N'; }));
      if (!fix_.mode) fix_.mode = modes[0];
    }
    if (sats) fix_.num_sats = sats;
    if (hdop) fix_.hdop = hdop;
    if (alt) fix_.alt_msl_m = alt;
    if (sep) fix_.geoid_sep_m = sep;
    return true;
  }

  bool rmc(FieldReader& f, const NmeaSentence& s, std::size_t line) {
    const auto tod = f.time_of_day(0);
    const auto status = f.letter(1, "AV", "status");
    std::optional<double> lat, lon;
    f.position(2, 4, lat, lon);
    const auto knots = f.decimal(6, "speed");
    const auto course = f.decimal(7, "course");
    int y = 0, mo = 0, d = 0;
    const NmeaField date = parse_nmea_ddmmyy(f.raw(8), y, mo, d);
    if (date != NmeaField::ok && date != NmeaField::empty) f.fail(date, "date");
    const auto mode = f.letter(11, "ADEFMNPRSO", "mode indicator");
    if (f.failed() || !tod) return false;
    enter_epoch(*tod, line);
    set_position(kRmc, lat, lon, s.talker);
    if (status) {
      set_validity(kRmc, *status == 'A');
      fix_.status = status;
    }
    if (knots) fix_.speed_mps = *knots * kKnotToMps;
    if (course) fix_.course_deg = course;
    if (mode) fix_.mode = mode;
    if (date == NmeaField::ok) set_date(days_from_civil(y, mo, d));
    return true;
  }

  bool gll(FieldReader& f, const NmeaSentence& s, std::size_t line) {
    std::optional<double> lat, lon;
    f.position(0, 2, lat, lon);
    const auto tod = f.time_of_day(4);
    const auto status = f.letter(5, "AV", "status");
    const auto mode = f.letter(6, "ADEFMNPRSO", "mode indicator");
    if (f.failed() || !tod) return false;
    enter_epoch(*tod, line);
    set_position(kGll, lat, lon, s.talker);
    if (status) {
      set_validity(kGll, *status == 'A');
      if (!fix_.status) fix_.status = status;
    }
    if (mode && !fix_.mode) fix_.mode = mode;
    return true;
  }

  bool zda(FieldReader& f, std::size_t line) {
    const auto tod = f.time_of_day(0);
    const auto day = f.uint(1, "day");
    const auto month = f.uint(2, "month");
    const auto year = f.uint(3, "year");
    f.decimal(4, "local zone hours");  // validated only: fixes are UTC
    f.decimal(5, "local zone minutes");
    const bool date = day && month && year;
    if (date && !is_valid_civil_date(*year, *month, *day)) f.fail(NmeaField::out_of_range, "date");
    if (f.failed() || !tod) return false;
    enter_epoch(*tod, line);
    if (date) set_date(days_from_civil(*year, *month, *day));
    return true;
  }

  bool gst(FieldReader& f, std::size_t line) {
    const auto tod = f.time_of_day(0);
    const auto rms = f.decimal(1, "range RMS");
    const auto major = f.decimal(2, "semi-major sigma");
    const auto minor = f.decimal(3, "semi-minor sigma");
    const auto orient = f.decimal(4, "ellipse orientation");
    const auto slat = f.decimal(5, "latitude sigma");
    const auto slon = f.decimal(6, "longitude sigma");
    const auto salt = f.decimal(7, "altitude sigma");
    if (f.failed() || !tod) return false;
    enter_epoch(*tod, line);
    fix_.range_rms_m = rms;
    fix_.ellipse_major_m = major;
    fix_.ellipse_minor_m = minor;
    fix_.ellipse_orient_deg = orient;
    fix_.sigma_lat_m = slat;
    fix_.sigma_lon_m = slon;
    fix_.sigma_alt_m = salt;
    return true;
  }

  // GSA and VTG carry no time: they belong to the epoch whose timed sentences came last (receivers
  // emit each cycle's sentences together). Before any timed sentence they have nowhere to go.
  bool gsa(FieldReader& f) {
    f.letter(0, "AM", "selection mode");
    const auto type = f.uint(1, "fix type");
    if (type && (*type < 1 || *type > 3)) f.fail(NmeaField::out_of_range, "fix type");
    const auto pdop = f.decimal(14, "PDOP");
    const auto hdop = f.decimal(15, "HDOP");
    const auto vdop = f.decimal(16, "VDOP");
    if (f.failed() || !open_) return false;
    if (type) fix_.fix_type = type;
    if (pdop) fix_.pdop = pdop;
    if (hdop && !fix_.hdop) fix_.hdop = hdop;
    if (vdop) fix_.vdop = vdop;
    return true;
  }

  bool vtg(FieldReader& f) {
    const auto course = f.decimal(0, "course");
    const auto knots = f.decimal(4, "speed (knots)");
    const auto kmh = f.decimal(6, "speed (km/h)");
    const auto mode = f.letter(8, "ADEFMNPRSO", "mode indicator");
    if (f.failed() || !open_) return false;
    if (course) fix_.course_deg = course;
    if (knots) fix_.speed_mps = *knots * kKnotToMps;
    else if (kmh) fix_.speed_mps = *kmh * kKmhToMps;
    if (mode && !fix_.mode) fix_.mode = mode;
    return true;
  }

  // ---- epoch bookkeeping ----

  void enter_epoch(double tod, std::size_t line) {
    if (open_ && std::abs(tod - fix_.time_of_day_s) < kSameEpochTol_s) return;
    flush();
    open_ = true;
    fix_ = GnssFix{};
    fix_.time_of_day_s = tod;
    fix_.line = line;
    pos_rank_ = kNone;
    valid_rank_ = kNone;
    previous_day_ = false;
    if (last_tod_) {
      if (tod < *last_tod_ - kHalfDay_s) {
        // Midnight passed: the clock fell back by about a day. Advance the date until a date
        // sentence says otherwise.
        if (date_days_) {
          ++*date_days_;
          ++counters_.day_rollovers;
        }
      } else if (tod > *last_tod_ + kHalfDay_s) {
        // A late sentence from before midnight after we rolled over: it keeps yesterday's date and
        // does not move the clock.
        previous_day_ = true;
      }
    }
    if (!previous_day_) last_tod_ = tod;
    if (date_days_) epoch_days_ = *date_days_ - (previous_day_ ? 1 : 0);
    else epoch_days_.reset();
  }

  void set_date(std::int64_t days) {
    epoch_days_ = days;
    date_days_ = days + (previous_day_ ? 1 : 0);
  }

  void set_position(Rank rank, const std::optional<double>& lat, const std::optional<double>& lon,
                    std::string_view talker) {
    if (!lat || !lon || rank <= pos_rank_) return;
    pos_rank_ = rank;
    fix_.lat_deg = *lat;
    fix_.lon_deg = *lon;
    fix_.talker = std::string(talker);
  }

  void set_validity(Rank rank, bool valid) {
    if (rank <= valid_rank_) return;
    valid_rank_ = rank;
    fix_.valid = valid;
  }

  void flush() {
    if (!open_) return;
    open_ = false;
    if (pos_rank_ == kNone) {
      ++counters_.epochs_without_position;
      return;
    }
    if (!fix_.valid && !options_.keep_invalid_fixes) {
      ++counters_.invalid_fixes_dropped;
      return;
    }
    if (epoch_days_) {
      fix_.date_known = true;
      fix_.t_unix_s = static_cast<double>(*epoch_days_) * 86400.0 + fix_.time_of_day_s;
    }
    if (fix_.alt_msl_m && fix_.geoid_sep_m) fix_.alt_hae_m = *fix_.alt_msl_m + *fix_.geoid_sep_m;
    result_.fixes.push_back(std::move(fix_));
  }

  const std::string& name_;
  const NmeaReadOptions& options_;
  NmeaReadResult& result_;
  NmeaCounters& counters_;

  bool open_ = false;
  GnssFix fix_;
  int pos_rank_ = kNone;
  int valid_rank_ = kNone;
  bool previous_day_ = false;
  std::optional<std::int64_t> epoch_days_;  // date of the open epoch (days since 1970-01-01)
  std::optional<std::int64_t> date_days_;   // the running date, for following epochs
  std::optional<double> last_tod_;
};

// Next line of `text` from `pos`: ends at LF, CRLF or a lone CR (old Mac-style captures).
bool next_line(std::string_view text, std::size_t& pos, std::string_view& line) {
  if (pos >= text.size()) return false;
  std::size_t end = pos;
  while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
  line = text.substr(pos, end - pos);
  pos = end;
  if (pos == text.size()) return true;
  const bool cr = text[pos] == '\r';
  ++pos;
  if (cr && pos < text.size() && text[pos] == '\n') ++pos;  // CRLF is one line end
  return true;
}

bool is_blank_or_comment(std::string_view line) {
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == '\0') continue;
    return c == '#';  // gpsd logs (and many capture tools) start with '#' metadata lines
  }
  return true;
}

}  // namespace

NmeaReadResult parse_nmea_bytes(std::string_view bytes, const std::string& name, const NmeaReadOptions& options) {
  NmeaReadResult result;
  NmeaCounters& c = result.counters;
  c.nul_bytes = static_cast<std::size_t>(std::count(bytes.begin(), bytes.end(), '\0'));
  EpochAssembler assembler(name, options, result);
  std::vector<NmeaCandidate> candidates;
  NmeaSentence sentence;
  std::size_t well_formed = 0;
  std::size_t pos = 0;
  std::string_view raw_line;
  while (next_line(bytes, pos, raw_line)) {
    const std::size_t line = ++c.lines;
    bool wrapped = false;
    const std::string_view text = unwrap_android_nmea(raw_line, wrapped);
    if (wrapped) ++c.android_wrapped;
    if (is_blank_or_comment(text)) {
      ++c.non_nmea_lines;
      continue;
    }
    split_nmea_candidates(text, candidates);
    if (candidates.empty()) {
      ++c.non_nmea_lines;
      assembler.warn(line, "no NMEA sentence in line " + quoted(text));
      continue;
    }
    for (const NmeaCandidate& candidate : candidates) {
      ++c.sentences;
      const NmeaSentenceFault fault = parse_nmea_sentence(candidate, sentence);
      if (fault != NmeaSentenceFault::none) {
        if (fault == NmeaSentenceFault::bad_checksum) ++c.bad_checksum;
        else if (fault == NmeaSentenceFault::interrupted) ++c.interrupted;
        else ++c.bad_syntax;
        assembler.warn(line, std::string(to_string(fault)) + ": " + quoted(candidate.text));
        continue;
      }
      ++well_formed;
      if (!sentence.has_checksum) {
        ++c.missing_checksum;
        if (options.require_checksum) {
          assembler.warn(line, "no checksum (required): " + quoted(candidate.text));
          continue;
        }
      }
      if (sentence.proprietary) {
        ++c.proprietary;
      } else if (!find_type(sentence.type)) {
        ++c.unsupported;
      } else {
        assembler.add(sentence, candidate.text, line);
      }
    }
  }
  assembler.finish();
  if (well_formed == 0) {
    throw InputError(name, "", "no NMEA 0183 sentence found in " + std::to_string(c.lines) + " lines (" +
                                   std::to_string(c.sentences) + " candidates, " + std::to_string(c.bad_checksum) +
                                   " with wrong checksum); expected lines like \"$GPGGA,...*hh\"");
  }
  return result;
}

NmeaReadResult read_nmea(const std::string& path, const NmeaReadOptions& options) {
  return parse_nmea_bytes(read_file_bytes(path, "NMEA 0183 sentences"), path, options);
}

}  // namespace georeg::io
