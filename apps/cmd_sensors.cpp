#include "apps/commands.hpp"

#include "io/error.hpp"
#include "io/gnss_fix_csv.hpp"
#include "io/nmea.hpp"
#include "trajectory/time_checks.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <iostream>
#include <memory>

namespace georeg::apps {

namespace {

enum class GnssFormat { Nmea, FixesCsv };

/// By `--format`, else by extension: .csv = fixes CSV, anything else (.nmea .log .txt ...) = NMEA.
GnssFormat gnss_format(const std::string& path, const std::string& forced) {
  if (forced == "nmea") return GnssFormat::Nmea;
  if (forced == "csv") return GnssFormat::FixesCsv;
  if (!forced.empty()) throw std::invalid_argument("--format: unknown format '" + forced + "' (expected nmea or csv)");
  std::string ext = path.substr(std::min(path.size(), path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.')));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".csv" ? GnssFormat::FixesCsv : GnssFormat::Nmea;
}

struct GnssInput {
  std::vector<io::GnssFix> fixes;
  std::unique_ptr<io::NmeaReadResult> nmea;  // counters and warnings, for NMEA input
};

GnssInput read_gnss(const std::string& path, GnssFormat format) {
  GnssInput in;
  if (format == GnssFormat::FixesCsv) {
    in.fixes = io::read_fixes_csv(path);
  } else {
    in.nmea = std::make_unique<io::NmeaReadResult>(io::read_nmea(path));
    in.fixes = in.nmea->fixes;
  }
  return in;
}

void print_nmea_faults(const io::NmeaCounters& c) {
  std::printf("  records: %zu lines, %zu sentences, %zu used; skipped: %zu bad checksum, %zu interrupted, "
              "%zu bad syntax, %zu bad field count, %zu bad number, %zu out of range, %zu without time; "
              "%zu without checksum (accepted), %zu proprietary and %zu unsupported (ignored), %zu non-NMEA lines, "
              "%zu NUL bytes, %zu invalid fixes dropped\n",
              c.lines, c.sentences, c.used, c.bad_checksum, c.interrupted, c.bad_syntax, c.bad_field_count,
              c.bad_number, c.out_of_range, c.no_time, c.missing_checksum, c.proprietary, c.unsupported,
              c.non_nmea_lines, c.nul_bytes, c.invalid_fixes_dropped);
}

int inspect(const std::vector<std::string>& files, const std::string& forced) {
  for (const std::string& path : files) {
    const GnssFormat format = gnss_format(path, forced);
    const GnssInput in = read_gnss(path, format);
    std::printf("%s: GNSS fixes (%s), units: latitude/longitude deg WGS 84, heights m, time UTC\n", path.c_str(),
                format == GnssFormat::Nmea ? "NMEA 0183" : "fixes CSV");
    std::vector<double> t;
    std::size_t undated = 0;
    for (const io::GnssFix& f : in.fixes) {
      if (f.date_known) {
        t.push_back(f.t_unix_s);
      } else {
        ++undated;
      }
    }
    const trajectory::TimeCheckReport report = trajectory::check_times(t, "fixes", trajectory::TimeScale::Unix);
    std::printf("  %zu fixes (%zu without a date: no RMC/ZDA before them)\n", in.fixes.size(), undated);
    if (!t.empty()) std::printf("  %s\n", report.brief_report().c_str());
    for (const trajectory::TimeGap& g : report.gaps) {
      std::printf("  gap after fix %zu: %.3f s (%.3f .. %.3f)\n", g.index, g.length_s, g.start_s, g.end_s);
    }
    if (in.nmea) {
      print_nmea_faults(in.nmea->counters);
      // The first few say what kind of damage the file has; the counters above say how much.
      constexpr std::size_t kShown = 10;
      const auto& w = in.nmea->warnings;
      for (std::size_t k = 0; k < std::min(w.size(), kShown); ++k) std::printf("  warning: %s\n", w[k].c_str());
      const std::size_t more = w.size() + in.nmea->counters.warnings_dropped - std::min(w.size(), kShown);
      if (more > 0) std::printf("  (%zu more warnings)\n", more);
    }
  }
  return 0;
}

int convert(const std::string& input, const std::string& out, const std::string& forced) {
  const GnssInput in = read_gnss(input, gnss_format(input, forced));
  if (in.fixes.empty()) throw io::InputError(input, "", "no GNSS fix with a position to convert");
  io::write_fixes_csv(out, in.fixes);
  std::printf("georeg sensors convert: %zu fixes from %s to %s\n", in.fixes.size(), input.c_str(), out.c_str());
  if (in.nmea) {
    const io::NmeaCounters& c = in.nmea->counters;
    const std::size_t skipped = c.bad_checksum + c.interrupted + c.bad_syntax + c.bad_field_count + c.bad_number +
                                c.out_of_range + c.no_time;
    if (skipped > 0) std::printf("  %zu malformed sentences skipped (georeg sensors inspect lists them)\n", skipped);
  }
  return 0;
}

}  // namespace

void add_sensors_command(CLI::App& app, Command& run) {
  CLI::App* cmd = app.add_subcommand("sensors", "Inspect and convert sensor logs (GNSS: NMEA 0183, fixes CSV)");
  cmd->require_subcommand(1);

  auto inspect_files = std::make_shared<std::vector<std::string>>();
  auto inspect_format = std::make_shared<std::string>();
  CLI::App* ins = cmd->add_subcommand("inspect", "Per file: rate, span, gaps, bad records, units");
  ins->add_option("files", *inspect_files, "Log files")->required();
  ins->add_option("--format", *inspect_format, "nmea | csv (default: by extension, .csv = fixes CSV)");
  ins->callback([&run, inspect_files, inspect_format]() {
    run = [inspect_files, inspect_format]() { return inspect(*inspect_files, *inspect_format); };
  });

  auto in = std::make_shared<std::string>(), out = std::make_shared<std::string>(), format = std::make_shared<std::string>();
  CLI::App* conv = cmd->add_subcommand("convert", "GNSS fixes to CSV: t_unix_s,lat_deg,lon_deg,alt_msl_m,alt_hae_m,quality,num_sats,hdop");
  conv->add_option("input", *in, "NMEA log or fixes CSV")->required();
  conv->add_option("--out", *out, "Fixes CSV to write")->required();
  conv->add_option("--format", *format, "nmea | csv (default: by extension)");
  conv->callback([&run, in, out, format]() { run = [in, out, format]() { return convert(*in, *out, *format); }; });
}

}  // namespace georeg::apps
