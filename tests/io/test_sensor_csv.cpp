// Sensor CSV ingest: the comma2k19 IMU and CAN files through the shipped example maps, every unit
// conversion on small synthetic files, and a bad-input corpus whose errors name file and problem.

#include "io/error.hpp"
#include "core/constants.hpp"
#include "io/sensor_csv.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

namespace fs = std::filesystem;
using namespace georeg::io;
using georeg::test::data_path;
using georeg::test::repo_test_path;

namespace {


std::string sensors(const std::string& name) { return repo_test_path("sensors/" + name); }
std::string example(const std::string& name) { return repo_test_path("../../examples/" + name); }

// The error must name the file (by its name) and contain every phrase of the problem.
void expect_error(const std::function<void()>& f, const std::string& file, std::initializer_list<const char*> phrases) {
  try {
    f();
    ADD_FAILURE() << "no error for " << file;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fs::path(file).filename().string()), std::string::npos) << what;
    for (const char* p : phrases) EXPECT_NE(what.find(p), std::string::npos) << "missing '" << p << "' in: " << what;
  }
}

const SensorStream& stream(const SensorCsvData& d, const std::string& name) {
  const SensorStream* s = d.find(name);
  if (!s) throw std::runtime_error("no stream " + name);
  return *s;
}

}  // namespace

TEST(SensorCsv, Comma2k19ImuWithExampleMap) {
  const std::string csv = data_path("trajectory/comma2k19_example1/csv/imu.csv");
  if (!fs::exists(csv)) GTEST_SKIP() << "no data: " << csv;
  const SensorCsvData d = read_sensor_csv(csv, load_sensor_csv_map(example("comma2k19_imu.yaml")));
  EXPECT_EQ(d.rows, 6256u);
  EXPECT_EQ(d.nan_dropped, 0u);
  EXPECT_EQ(d.time_scale, "t_boot");
  const SensorStream& gz = stream(d, "gyro_z");
  const SensorStream& az = stream(d, "accel_z");
  ASSERT_EQ(gz.t_s.size(), 6256u);
  ASSERT_EQ(az.value.size(), 6256u);
  EXPECT_EQ(gz.unit, "rad/s");
  EXPECT_EQ(az.unit, "m/s^2");
  // First row: already SI in the file, so exact.
  EXPECT_EQ(gz.t_s[0], 46408.580034);
  EXPECT_EQ(stream(d, "gyro_x").value[0], -0.018325806);
  EXPECT_EQ(stream(d, "gyro_y").value[0], 0.0058135986);
  EXPECT_EQ(gz.value[0], 0.0037231445);
  EXPECT_EQ(stream(d, "accel_x").value[0], 1.0743713);
  EXPECT_EQ(stream(d, "accel_y").value[0], -0.12921143);
  EXPECT_EQ(az.value[0], -9.5449677);
  EXPECT_EQ(stream(d, "gyro_uncal_down").value[0], 0.07208252);
  EXPECT_EQ(stream(d, "gyro_bias_down").value[0], 0.068359375);
  EXPECT_EQ(stream(d, "gyro_bias_down").unit, "rad/s");
}

TEST(SensorCsv, Comma2k19CanWithExampleMap) {
  const std::string csv = data_path("trajectory/comma2k19_example1/csv/can_speed.csv");
  if (!fs::exists(csv)) GTEST_SKIP() << "no data: " << csv;
  const SensorCsvData d = read_sensor_csv(csv, load_sensor_csv_map(example("comma2k19_can.yaml")));
  EXPECT_EQ(d.rows, 4974u);
  const SensorStream& v = stream(d, "odo_speed");
  ASSERT_EQ(v.value.size(), 4974u);
  EXPECT_EQ(v.unit, "m/s");
  EXPECT_EQ(v.t_s[0], 46408.589503);
  EXPECT_EQ(v.value[0], 7.974305556);
  EXPECT_EQ(stream(d, "wheel_fl").value[0], 8.016666667);
  EXPECT_EQ(stream(d, "wheel_rr").value[0], 7.958333333);
}

TEST(SensorCsv, DegreesPerSecondToRadiansPerSecond) {
  const SensorCsvData d = read_sensor_csv(sensors("yaw_deg.csv"), load_sensor_csv_map(sensors("yaw_deg.yaml")));
  const SensorStream& gz = stream(d, "gyro_z");  // yaw_rate fills gyro_z
  ASSERT_EQ(gz.value.size(), 3u);
  EXPECT_EQ(gz.value[0], 10.0 * georeg::kRadPerDeg);
  EXPECT_EQ(gz.value[1], -20.0 * georeg::kRadPerDeg);
  EXPECT_EQ(gz.value[2], 90.0 * georeg::kRadPerDeg);
  EXPECT_EQ(gz.t_s[2], 0.02);
}

TEST(SensorCsv, GravityKmhDegPerHourAndMilliseconds) {
  const SensorCsvData d = read_sensor_csv(sensors("units.csv"), load_sensor_csv_map(sensors("units.yaml")));
  const SensorStream& ax = stream(d, "accel_x");
  const SensorStream& v = stream(d, "odo_speed");
  const SensorStream& r = stream(d, "rate_h");
  ASSERT_EQ(ax.value.size(), 3u);
  EXPECT_EQ(ax.t_s[1], 10 * 1e-3);
  EXPECT_EQ(ax.value[0], 9.80665);
  EXPECT_EQ(ax.value[1], -0.5 * 9.80665);
  EXPECT_DOUBLE_EQ(v.value[0], 10.0);
  EXPECT_DOUBLE_EQ(v.value[1], 20.0);
  EXPECT_DOUBLE_EQ(v.value[2], 5.0);
  EXPECT_DOUBLE_EQ(r.value[0], georeg::kRadPerDeg);  // 3600 deg/h = 1 deg/s
  EXPECT_EQ(r.unit, "rad/s");
}

TEST(SensorCsv, IncrementsAndPulsesBecomeRates) {
  const SensorCsvData d = read_sensor_csv(sensors("units.csv"), load_sensor_csv_map(sensors("increments.yaml")));
  const SensorStream& gz = stream(d, "gyro_z");
  const SensorStream& v = stream(d, "odo_speed");
  // The first row has no interval before it, so no rate: 3 rows give 2 samples.
  ASSERT_EQ(gz.value.size(), 2u);
  ASSERT_EQ(v.value.size(), 2u);
  EXPECT_EQ(gz.t_s[0], 0.01);
  EXPECT_DOUBLE_EQ(gz.value[0], 0.5 * georeg::kRadPerDeg / 0.01);
  EXPECT_DOUBLE_EQ(gz.value[1], -1.0 * georeg::kRadPerDeg / 0.02);
  EXPECT_DOUBLE_EQ(v.value[0], 20.0 / 100.0 / 0.01);  // 20 pulses, 100 pulses/m, 10 ms -> 20 m/s
  EXPECT_DOUBLE_EQ(v.value[1], 50.0 / 100.0 / 0.02);
}

TEST(SensorCsv, NanSamplesAreDroppedAndCounted) {
  const SensorCsvData d = read_sensor_csv(sensors("nan_values.csv"), load_sensor_csv_map(sensors("yaw_deg.yaml")));
  EXPECT_EQ(d.rows, 5u);
  EXPECT_EQ(d.nan_dropped, 2u);
  const SensorStream& gz = stream(d, "gyro_z");
  EXPECT_EQ(gz.nan_dropped, 2u);
  ASSERT_EQ(gz.t_s.size(), 3u);
  EXPECT_EQ(gz.t_s[1], 0.02);
  EXPECT_EQ(gz.value[2], 50.0 * georeg::kRadPerDeg);
}

TEST(SensorCsv, BadCsvCorpusNamesFileAndProblem) {
  const SensorCsvMap map = load_sensor_csv_map(sensors("yaw_deg.yaml"));
  auto read = [&](const std::string& name) { return [&map, name] { read_sensor_csv(sensors(name), map); }; };
  expect_error(read("truncated.csv"), "truncated.csv", {"line 4", "truncated last line"});
  expect_error(read("missing_column.csv"), "missing_column.csv", {"missing column 'gz_dps'", "gyro.yaw_rate"});
  expect_error(read("non_monotonic.csv"), "non_monotonic.csv", {"line 5", "monotonic"});
  expect_error(read("bad_number.csv"), "bad_number.csv", {"line 3", "column 'gz_dps'", "expected a number", "1O.5"});
  expect_error(read("empty.csv"), "empty.csv", {"file is empty"});
  expect_error(read("binary_garbage.csv"), "binary_garbage.csv", {"not a text CSV"});
  expect_error(read("no_such_file.csv"), "no_such_file.csv", {"cannot open"});
}

TEST(SensorCsv, BadMapCorpusNamesFileAndKey) {
  auto load = [](const std::string& name) { return [name] { load_sensor_csv_map(sensors(name)); }; };
  expect_error(load("bad_unit.yaml"), "bad_unit.yaml", {"line 4", "gyro.yaw_rate.unit", "unknown unit 'deg/min'"});
  expect_error(load("unknown_key.yaml"), "unknown_key.yaml", {"line 4", "gyro.yaw_rate.unti", "unknown key"});
  expect_error(load("missing_unit.yaml"), "missing_unit.yaml", {"accel.x.unit", "missing unit"});
}

TEST(SensorCsv, ValidateNamesTheBadField) {
  SensorCsvMap m;
  m.time = {"t", "s"};
  EXPECT_THROW(m.validate(), std::invalid_argument);  // no quantity
  m.odo_pulses_column = "ticks";
  try {
    m.validate();
    ADD_FAILURE() << "pulses_per_m = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pulses_per_m"), std::string::npos) << e.what();
  }
  m.pulses_per_m = 1000.0;
  EXPECT_NO_THROW(m.validate());
  m.gyro_increments = true;
  m.gyro[0] = {"gx", "rad/s"};  // a rate unit for increments
  try {
    m.validate();
    ADD_FAILURE() << "rate unit accepted for increments";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gyro.x.unit"), std::string::npos) << e.what();
  }
}
