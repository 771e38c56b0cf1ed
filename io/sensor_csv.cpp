#include "io/sensor_csv.hpp"

#include "core/constants.hpp"
#include "io/error.hpp"
#include "io/file_buffer.hpp"
#include "io/text_parse.hpp"
#include "io/yaml_reader.hpp"


#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <set>
#include <stdexcept>

namespace georeg::io {

namespace {

constexpr double kStandardGravity = 9.80665;  // m/s^2, the CGPM value "g" means in accelerometer specs

// A unit label at the edge, the factor that takes it to SI, and the SI label it becomes.
struct Unit {
  const char* label;
  double to_si;
  const char* si;
};

constexpr Unit kTimeUnits[] = {{"s", 1.0, "s"}, {"ms", 1e-3, "s"}, {"us", 1e-6, "s"}, {"ns", 1e-9, "s"}};
constexpr Unit kRateUnits[] = {{"rad/s", 1.0, "rad/s"}, {"deg/s", kRadPerDeg, "rad/s"}, {"deg/h", kRadPerDeg / 3600.0, "rad/s"}};
constexpr Unit kAngleUnits[] = {{"rad", 1.0, "rad"}, {"deg", kRadPerDeg, "rad"}};
constexpr Unit kAccelUnits[] = {{"m/s^2", 1.0, "m/s^2"}, {"g", kStandardGravity, "m/s^2"}};
constexpr Unit kSpeedUnits[] = {{"m/s", 1.0, "m/s"}, {"km/h", 1.0 / 3.6, "m/s"}};
// Any other scalar (wheel speeds, steering angle, magnetometer, ...): the small table of units
// the shared data and typical loggers use.
constexpr Unit kScalarUnits[] = {{"1", 1.0, "1"},         {"m", 1.0, "m"},         {"s", 1.0, "s"},
                                 {"m/s", 1.0, "m/s"},     {"km/h", 1.0 / 3.6, "m/s"}, {"m/s^2", 1.0, "m/s^2"},
                                 {"g", kStandardGravity, "m/s^2"}, {"rad", 1.0, "rad"}, {"deg", kRadPerDeg, "rad"},
                                 {"rad/s", 1.0, "rad/s"}, {"deg/s", kRadPerDeg, "rad/s"}, {"deg/h", kRadPerDeg / 3600.0, "rad/s"},
                                 {"T", 1.0, "T"},         {"uT", 1e-6, "T"}};

template <std::size_t N>
const Unit* find_unit(const Unit (&table)[N], const std::string& label) {
  for (const Unit& u : table)
    if (label == u.label) return &u;
  return nullptr;
}

template <std::size_t N>
std::string unit_list(const Unit (&table)[N]) {
  std::string s;
  for (const Unit& u : table) s += (s.empty() ? "" : " | ") + std::string(u.label);
  return s;
}

template <std::size_t N>
void check_column(const SensorColumn& c, const std::string& field, const Unit (&table)[N]) {
  if (!c.mapped()) return;
  if (c.unit.empty()) throw std::invalid_argument(field + ".unit: missing, expected " + unit_list(table));
  if (!find_unit(table, c.unit))
    throw std::invalid_argument(field + ".unit: unknown unit '" + c.unit + "', expected " + unit_list(table));
}

const char* kAxes[3] = {"x", "y", "z"};

}  // namespace

void SensorCsvMap::validate() const {
  if (!time.mapped()) throw std::invalid_argument("time.column: missing, every stream needs a time column");
  if (time.unit.empty()) throw std::invalid_argument("time.unit: missing, expected " + unit_list(kTimeUnits));
  check_column(time, "time", kTimeUnits);
  bool any_gyro = false;
  for (int i = 0; i < 3; ++i) {
    const std::string f = std::string("gyro.") + kAxes[i];
    if (gyro_increments) check_column(gyro[i], f, kAngleUnits); else check_column(gyro[i], f, kRateUnits);
    any_gyro = any_gyro || gyro[i].mapped();
  }
  if (gyro_increments) check_column(yaw_rate, "gyro.yaw_rate", kAngleUnits);
  else check_column(yaw_rate, "gyro.yaw_rate", kRateUnits);
  // Both would fill gyro_z: refuse rather than pick one silently.
  if (yaw_rate.mapped() && gyro[2].mapped()) throw std::invalid_argument("gyro.yaw_rate: give either yaw_rate or z, not both");
  for (int i = 0; i < 3; ++i) check_column(accel[i], std::string("accel.") + kAxes[i], kAccelUnits);
  check_column(odo_speed, "odometer.speed", kSpeedUnits);
  if (!odo_pulses_column.empty()) {
    if (odo_speed.mapped()) throw std::invalid_argument("odometer.pulses: give either speed or pulses, not both");
    if (!(pulses_per_m > 0.0) || !std::isfinite(pulses_per_m))
      throw std::invalid_argument("odometer.pulses.pulses_per_m: must be a finite number > 0");
  }
  std::set<std::string> names;
  for (const Scalar& s : scalars) {
    if (s.name.empty()) throw std::invalid_argument("scalars: a scalar needs a name");
    if (!names.insert(s.name).second) throw std::invalid_argument("scalars." + s.name + ": declared twice");
    if (!s.col.mapped()) throw std::invalid_argument("scalars." + s.name + ".column: missing");
    check_column(s.col, "scalars." + s.name, kScalarUnits);
  }
  const bool any = any_gyro || yaw_rate.mapped() || accel[0].mapped() || accel[1].mapped() || accel[2].mapped() ||
                   odo_speed.mapped() || !odo_pulses_column.empty() || !scalars.empty();
  if (!any) throw std::invalid_argument("map: declares no quantity besides time");
}

// ---------------------------------------------------------------------------------------------
// YAML edge

namespace {

/// Column maps: the key-checked reader plus the two shapes only maps have.
struct YamlCtx : YamlReader {
  using YamlReader::YamlReader;
  std::string scalar(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a single value");
    return n.as<std::string>();
  }
  SensorColumn column(const YAML::Node& n, const std::string& key, bool unit_required = true) const {
    keys(n, key, {"column", "unit"});
    SensorColumn c;
    if (!n["column"]) fail(n, key + ".column", "missing column name");
    c.column = scalar(n["column"], key + ".column");
    if (n["unit"]) c.unit = scalar(n["unit"], key + ".unit");
    else if (unit_required) fail(n, key + ".unit", "missing unit");
    return c;
  }
};

}  // namespace

SensorCsvMap load_sensor_csv_map(const std::string& yaml_path) {
  const YamlCtx y(yaml_path);
  const YAML::Node root = y.load("a sensor CSV column map (YAML)");
  SensorCsvMap map;
  try {
    y.keys(root, "", {"time", "gyro", "accel", "odometer", "scalars"});
    if (!root["time"]) y.fail(root, "time", "missing time column");
    {
      const YAML::Node t = root["time"];
      y.keys(t, "time", {"column", "unit", "scale"});
      if (!t["column"]) y.fail(t, "time.column", "missing column name");
      map.time.column = y.scalar(t["column"], "time.column");
      if (!t["unit"]) y.fail(t, "time.unit", "missing unit");
      map.time.unit = y.scalar(t["unit"], "time.unit");
      if (t["scale"]) map.time_scale = y.scalar(t["scale"], "time.scale");
    }
    if (const YAML::Node g = root["gyro"]) {
      y.keys(g, "gyro", {"x", "y", "z", "yaw_rate", "increments"});
      for (int i = 0; i < 3; ++i)
        if (g[kAxes[i]]) map.gyro[i] = y.column(g[kAxes[i]], std::string("gyro.") + kAxes[i]);
      if (g["yaw_rate"]) map.yaw_rate = y.column(g["yaw_rate"], "gyro.yaw_rate");
      if (g["increments"]) {
        const std::string v = y.scalar(g["increments"], "gyro.increments");
        if (v != "true" && v != "false") y.fail(g["increments"], "gyro.increments", "expected true or false");
        map.gyro_increments = v == "true";
      }
    }
    if (const YAML::Node a = root["accel"]) {
      y.keys(a, "accel", {"x", "y", "z"});
      for (int i = 0; i < 3; ++i)
        if (a[kAxes[i]]) map.accel[i] = y.column(a[kAxes[i]], std::string("accel.") + kAxes[i]);
    }
    if (const YAML::Node o = root["odometer"]) {
      y.keys(o, "odometer", {"speed", "pulses"});
      if (o["speed"]) map.odo_speed = y.column(o["speed"], "odometer.speed");
      if (const YAML::Node p = o["pulses"]) {
        y.keys(p, "odometer.pulses", {"column", "pulses_per_m"});
        if (!p["column"]) y.fail(p, "odometer.pulses.column", "missing column name");
        map.odo_pulses_column = y.scalar(p["column"], "odometer.pulses.column");
        if (!p["pulses_per_m"]) y.fail(p, "odometer.pulses.pulses_per_m", "missing (pulses per metre)");
        const std::string v = y.scalar(p["pulses_per_m"], "odometer.pulses.pulses_per_m");
        if (!parse_double(v, map.pulses_per_m)) y.fail(p["pulses_per_m"], "odometer.pulses.pulses_per_m", "expected a number, found " + quoted(v));
      }
    }
    if (const YAML::Node s = root["scalars"]) {
      if (!s.IsMap()) y.fail(s, "scalars", "expected a mapping of name: {column, unit}");
      for (const auto& kv : s) {
        const std::string name = kv.first.as<std::string>();
        map.scalars.push_back({name, y.column(kv.second, "scalars." + name)});
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_path, "line " + std::to_string(e.mark.line + 1), "bad YAML value: " + e.msg);
  }
  try {
    map.validate();
  } catch (const std::invalid_argument& e) {
    // validate() names the field as a dotted path, which is the YAML key (the mapping is 1:1):
    // walk it to the deepest node present so the message can give the line too.
    const std::string what = e.what();
    const std::string field = what.substr(0, what.find(':'));
    YAML::Node node = root;
    for (std::size_t start = 0; start <= field.size();) {
      const std::size_t dot = std::min(field.find('.', start), field.size());
      const YAML::Node child = node.IsMap() ? node[field.substr(start, dot - start)] : YAML::Node();
      if (!child) break;
      node = child;
      start = dot + 1;
    }
    const YAML::Mark m = node.Mark();
    throw InputError(yaml_path, m.line >= 0 ? "line " + std::to_string(m.line + 1) : "", what);
  }
  return map;
}

// ---------------------------------------------------------------------------------------------
// CSV

const SensorStream* SensorCsvData::find(const std::string& name) const {
  for (const SensorStream& s : streams)
    if (s.name == name) return &s;
  return nullptr;
}

namespace {

// A mapped column bound to its output stream.
struct Binding {
  std::size_t stream;
  std::size_t column = 0;
  double to_si;
  bool increment;  // divide by the time step to the previous row
  std::string key; // map field, for messages
  std::string name;
};

/// Refuses a binary file: text CSV has no control bytes besides tab/CR/LF, and one NUL or similar
/// would otherwise surface as a confusing "bad number" far into the file.
void require_text(const std::string& csv_path, const std::string& bytes) {
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
      throw InputError(csv_path, "byte " + std::to_string(i), "not a text CSV (control byte " + std::to_string(c) + ")");
    }
  }
}

/// One output stream in `out` per mapped quantity, each bound to its column name and its factor
/// to SI (the column index is found in the header).
std::vector<Binding> bind_streams(const SensorCsvMap& map, SensorCsvData& out) {
  std::vector<Binding> bindings;
  auto add = [&](const std::string& name, const std::string& key, const std::string& column, const Unit* u, double extra,
                 bool increment, const char* si) {
    out.streams.push_back({name, si, {}, {}, 0});
    bindings.push_back({out.streams.size() - 1, 0, u ? u->to_si * extra : extra, increment, key, column});
  };
  for (int i = 0; i < 3; ++i) {
    const SensorColumn& g = (i == 2 && map.yaw_rate.mapped()) ? map.yaw_rate : map.gyro[i];
    if (!g.mapped()) continue;
    const Unit* u = map.gyro_increments ? find_unit(kAngleUnits, g.unit) : find_unit(kRateUnits, g.unit);
    add(std::string("gyro_") + kAxes[i], (i == 2 && map.yaw_rate.mapped()) ? "gyro.yaw_rate" : std::string("gyro.") + kAxes[i],
        g.column, u, 1.0, map.gyro_increments, "rad/s");
  }
  for (int i = 0; i < 3; ++i)
    if (map.accel[i].mapped())
      add(std::string("accel_") + kAxes[i], std::string("accel.") + kAxes[i], map.accel[i].column,
          find_unit(kAccelUnits, map.accel[i].unit), 1.0, false, "m/s^2");
  if (map.odo_speed.mapped())
    add("odo_speed", "odometer.speed", map.odo_speed.column, find_unit(kSpeedUnits, map.odo_speed.unit), 1.0, false, "m/s");
  if (!map.odo_pulses_column.empty())  // pulses per interval / (pulses per metre) = metres, / dt = m/s
    add("odo_speed", "odometer.pulses", map.odo_pulses_column, nullptr, 1.0 / map.pulses_per_m, true, "m/s");
  for (const SensorCsvMap::Scalar& s : map.scalars) {
    const Unit* u = find_unit(kScalarUnits, s.col.unit);
    add(s.name, "scalars." + s.name, s.col.column, u, 1.0, false, u->si);
  }
  return bindings;
}

/// Finds every bound column (and the time column, whose index it returns) in the header row.
std::size_t locate_columns(const std::string& csv_path, const std::string& where,
                           const std::vector<std::string_view>& fields, const SensorCsvMap& map,
                           std::vector<Binding>& bindings) {
  std::map<std::string_view, std::size_t> index;
  for (std::size_t c = 0; c < fields.size(); ++c) index.emplace(fields[c], c);
  auto locate = [&](const std::string& col, const std::string& key) {
    const auto it = index.find(col);
    if (it == index.end())
      throw InputError(csv_path, "header (" + where + ")", "missing column '" + col + "' (mapped as " + key + ")");
    return it->second;
  };
  const std::size_t time_col = locate(map.time.column, "time");
  for (Binding& b : bindings) b.column = locate(b.name, b.key);
  return time_col;
}

/// The data rows after the header, each appended to the bound streams of `out`.
struct RowParser {
  const std::string& csv_path;
  const SensorCsvMap& map;
  const std::vector<Binding>& bindings;
  SensorCsvData& out;
  double time_factor;
  std::size_t time_col = 0;
  bool have_prev = false;
  double prev_t = 0.0;

  double number(const std::vector<std::string_view>& fields, std::size_t col, const std::string& name,
                const std::string& where) const {
    double v = 0.0;
    if (!parse_double(fields[col], v) || std::isinf(v))
      throw InputError(csv_path, where + ", column '" + name + "'", "expected a number, found " + quoted(fields[col]));
    return v;
  }

  /// The row's time, which must be a number and later than the previous row's.
  double row_time(const std::vector<std::string_view>& fields, const std::string& where) const {
    const double t = number(fields, time_col, map.time.column, where) * time_factor;
    if (std::isnan(t)) throw InputError(csv_path, where + ", column '" + map.time.column + "'", "time is NaN");
    if (have_prev && !(t > prev_t)) {
      std::string problem = "time not increasing (";
      append_number(problem, t);  // shortest exact text: a ns step must not print as equal times
      problem += " s after ";
      append_number(problem, prev_t);
      throw InputError(csv_path, where, problem + " s): a stream must be monotonic");
    }
    return t;
  }

  void parse(const std::vector<std::string_view>& fields, const std::string& where) {
    const double t = row_time(fields, where);
    for (const Binding& b : bindings) {
      double v = number(fields, b.column, b.name, where);
      SensorStream& s = out.streams[b.stream];
      if (std::isnan(v)) {
        ++s.nan_dropped;
        ++out.nan_dropped;
        continue;
      }
      if (b.increment) {
        if (!have_prev) continue;  // no interval before the first row: no rate
        v /= (t - prev_t);
      }
      s.t_s.push_back(t);
      s.value.push_back(v * b.to_si);
    }
    prev_t = t;
    have_prev = true;
    ++out.rows;
  }
};

}  // namespace

SensorCsvData read_sensor_csv(const std::string& csv_path, const SensorCsvMap& map) {
  map.validate();
  const std::string bytes = read_file_bytes(csv_path, "a sensor CSV with a header row");
  require_text(csv_path, bytes);

  SensorCsvData out;
  out.time_scale = map.time_scale;
  std::vector<Binding> bindings = bind_streams(map, out);
  const double time_factor = find_unit(kTimeUnits, map.time.unit)->to_si;

  LineReader reader(bytes);
  std::string_view line;
  std::vector<std::string_view> fields;
  std::size_t n_fields = 0;
  bool have_header = false;
  RowParser rows{csv_path, map, bindings, out, time_factor};
  while (reader.next(line)) {
    if (line.empty() || line.front() == '#') continue;
    split_fields(line, fields);
    const std::string where = "line " + std::to_string(reader.line_number());
    if (!have_header) {
      rows.time_col = locate_columns(csv_path, where, fields, map, bindings);
      n_fields = fields.size();
      have_header = true;
      continue;
    }
    if (fields.size() < n_fields) {
      const bool at_eof = reader.offset() >= bytes.size();
      throw InputError(csv_path, where,
                       std::string(at_eof ? "truncated last line: " : "short line: ") + std::to_string(fields.size()) +
                           " of " + std::to_string(n_fields) + " fields");
    }
    rows.parse(fields, where);
  }
  if (!have_header) throw InputError(csv_path, "", "no header row, expected a sensor CSV with a header row");
  if (out.rows == 0) throw InputError(csv_path, "", "header but no data rows");
  return out;
}

}  // namespace georeg::io
