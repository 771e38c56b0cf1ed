// `georeg las info` in the library (pipeline/las_info.hpp): header and point statistics of a small
// LAS written here, and text fields that are not UTF-8 (Latin-1 bytes, a cut-off sequence), which
// the JSON must carry as U+FFFD with a warning naming the field instead of failing to dump.

#include "support/scratch_dir.hpp"
#include "io/las.hpp"
#include "pipeline/las_info.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

using namespace georeg;
using test::ScratchDir;

namespace {

constexpr const char* kReplacement = "\xEF\xBF\xBD";  // U+FFFD in UTF-8

io::PointCloud three_points() {
  io::PointCloud cloud;
  cloud.points = {{10.0, 20.0, 1.0}, {11.5, 19.0, 2.0}, {12.0, 21.25, 0.5}};
  return cloud;
}

bool mentions(const nlohmann::json& warnings, const std::string& field) {
  for (const auto& w : warnings) {
    if (w.get<std::string>().rfind(field + " ", 0) == 0) return true;
  }
  return false;
}

}  // namespace

TEST(LasInfo, CleanFileHasNoWarnings) {
  ScratchDir dir;
  io::LasWriteOptions o;
  o.wkt = "GEOGCS[\"WGS 84 \xC2\xB0\"]";  // valid UTF-8 (a degree sign): no warning
  io::write_las(dir.file("clean.las"), three_points(), o);

  const pipeline::LasInfo info = pipeline::read_las_info(dir.file("clean.las"));
  EXPECT_TRUE(info.warnings.empty());
  EXPECT_EQ(info.points.count, 3u);
  EXPECT_NEAR(info.points.min[0], 10.0, 1e-4);
  EXPECT_NEAR(info.points.max[1], 21.25, 1e-4);
  const nlohmann::json j = nlohmann::json::parse(pipeline::las_info_json(info).dump(2));
  EXPECT_FALSE(j.contains("warnings"));
  EXPECT_EQ(j["wkt"], o.wkt);
  EXPECT_EQ(j["points"]["count"], 3);
  const std::string text = pipeline::las_info_text(info);
  EXPECT_NE(text.find("points read             3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("bounds vs header      agree"), std::string::npos) << text;
  EXPECT_EQ(text.find("warning:"), std::string::npos) << text;
}

TEST(LasInfo, InvalidUtf8IsReplacedAndReported) {
  ScratchDir dir;
  io::LasWriteOptions o;
  o.generating_software = "Ter\xE9Scan";  // Latin-1 e-acute
  o.wkt = "PROJCS[\"Lambert 45\xB0N\"]";   // Latin-1 degree sign
  io::write_las(dir.file("latin1.las"), three_points(), o);

  const pipeline::LasInfo info = pipeline::read_las_info(dir.file("latin1.las"));
  ASSERT_EQ(info.warnings.size(), 2u);
  std::string dumped;
  ASSERT_NO_THROW(dumped = pipeline::las_info_json(info).dump(2));
  const nlohmann::json j = nlohmann::json::parse(dumped);
  EXPECT_EQ(j["generating_software"], std::string("Ter") + kReplacement + "Scan");
  EXPECT_EQ(j["wkt"], std::string("PROJCS[\"Lambert 45") + kReplacement + "N\"]");
  ASSERT_TRUE(j.contains("warnings"));
  EXPECT_TRUE(mentions(j["warnings"], "generating_software")) << j["warnings"].dump();
  EXPECT_TRUE(mentions(j["warnings"], "wkt")) << j["warnings"].dump();
  EXPECT_NE(j["warnings"][0].get<std::string>().find("index 3"), std::string::npos) << j["warnings"].dump();

  // The text shows the bytes as stored, and says which field holds them.
  const std::string text = pipeline::las_info_text(info);
  EXPECT_NE(text.find("'Ter\xE9Scan'"), std::string::npos);
  EXPECT_NE(text.find("warning: generating_software "), std::string::npos) << text;
  EXPECT_NE(text.find("warning: wkt "), std::string::npos) << text;
}

TEST(LasInfo, InvalidUtf8InSystemIdentifierAndVlr) {
  ScratchDir dir;
  io::write_las(dir.file("base.las"), three_points());
  io::LasFile file = io::read_las_file(dir.file("base.las"));
  file.header.system_identifier = "scanner \xFF";
  io::LasVlr vlr;
  vlr.user_id = "georeg_test";
  vlr.record_id = 1;
  vlr.description = "cut off \xE2\x82";  // the first two bytes of a three-byte sequence
  vlr.payload = "payload";
  file.header.vlrs.push_back(vlr);
  io::write_las_file(dir.file("bad.las"), file);

  const pipeline::LasInfo info = pipeline::read_las_info(dir.file("bad.las"));
  const std::string vlr_field = "vlrs[" + std::to_string(info.header.vlrs.size() - 1) + "].description";
  const nlohmann::json j = nlohmann::json::parse(pipeline::las_info_json(info).dump(2));
  EXPECT_EQ(j["system_identifier"], std::string("scanner ") + kReplacement);
  EXPECT_EQ(j["vlrs"].back()["description"], std::string("cut off ") + kReplacement + kReplacement);
  EXPECT_TRUE(mentions(j["warnings"], "system_identifier")) << j["warnings"].dump();
  EXPECT_TRUE(mentions(j["warnings"], vlr_field)) << j["warnings"].dump();
  EXPECT_EQ(j["warnings"].size(), 2u) << j["warnings"].dump();
}
