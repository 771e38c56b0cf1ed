// `georeg las info` on the built binary: the JSON header report of PDAL's sample files, and bad
// input (LAZ, missing file) as one `error:` line.

#include "cli_fixture.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

using georeg::test::data_path;

TEST_F(Cli, LasInfoJsonReportsHeaderBoundsAndReturnsOfSimpleLas) {
  const CliRun r = run("las info --json " + data_path("pointclouds/las_laz_samples/pdal/simple.las"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["version"], "1.2");
  EXPECT_EQ(j["point_format"], 3);
  EXPECT_EQ(j["point_record_length"], 34);
  EXPECT_EQ(j["point_count"], 1065);
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(j["scale"][a].get<double>(), 0.01);
  const double min[3] = {635619.85, 848899.70, 406.59}, max[3] = {638982.55, 853535.43, 586.38};
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(j["min"][a].get<double>(), min[a], 1e-6);
    EXPECT_NEAR(j["max"][a].get<double>(), max[a], 1e-6);
    EXPECT_NEAR(j["points"]["min"][a].get<double>(), min[a], 1e-6);  // "bbox ok"
    EXPECT_NEAR(j["points"]["max"][a].get<double>(), max[a], 1e-6);
  }
  EXPECT_EQ(j["offset"].size(), 3u);
  EXPECT_TRUE(j["vlrs"].is_array());
  EXPECT_TRUE(j["vlrs"].empty());
  EXPECT_EQ(j["generating_software"], "TerraScan");
  EXPECT_EQ(j["points"]["count"], 1065);
  std::uint64_t by_return = 0;
  for (const auto& [k, n] : j["points"]["by_return"].items()) by_return += n.get<std::uint64_t>();
  EXPECT_EQ(by_return, 1065u);
}

TEST_F(Cli, LasInfoJsonListsTheGeoTiffAndWktVlrsOfAutzen) {
  const CliRun r = run("las info --json " + data_path("pointclouds/las_laz_samples/pdal/autzen_trim.las"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["version"], "1.2");
  EXPECT_EQ(j["point_format"], 3);
  EXPECT_EQ(j["point_count"], 110000);
  EXPECT_NEAR(j["min"][0].get<double>(), 636001.76, 1e-6);
  EXPECT_NEAR(j["max"][2].get<double>(), 520.51, 1e-6);
  ASSERT_EQ(j["vlrs"].size(), 5u);  // GeoTIFF 34735/6/7 and WKT 2112 twice
  int geotiff = 0, wkt = 0;
  for (const auto& v : j["vlrs"]) {
    EXPECT_TRUE(v.contains("user_id") && v.contains("description") && v.contains("length"));
    const int id = v["record_id"];
    geotiff += id >= 34735 && id <= 34737;
    wkt += id == 2112;
  }
  EXPECT_EQ(geotiff, 3);
  EXPECT_EQ(wkt, 2);
}

TEST_F(Cli, LasInfoFailsOnLazAndMissingFilesNamingThem) {
  CliRun r = run("las info " + data_path("pointclouds/las_laz_samples/pdal/simple.laz"));
  expect_error(r, {"simple.laz", "LAZ not supported yet"});
  r = run("las info " + path("missing.las"));
  expect_error(r, {"missing.las", "cannot open"});
}
