#include <cmath>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "io/json.h"

namespace hvio {
namespace {

TEST(Json, WritesNestedDocumentThatParsesBack) {
  Json doc = Json::object();
  doc["frame"] = "enu";
  doc["count"] = 3;
  doc["t_ns"] = int64_t{1'700'000'000'000'000'000};
  doc["ok"] = true;
  doc["rmse"]["x"] = 0.125;
  doc["missing"] = Json();
  doc["nan"] = std::nan("");
  doc["text"] = "a \"quoted\"\nline";
  Json list = Json::array();
  list.push(1.5);
  list.push(Json::object());
  doc["list"] = list;
  const YAML::Node back = YAML::Load(doc.dump());
  EXPECT_EQ(back["frame"].as<std::string>(), "enu");
  EXPECT_EQ(back["count"].as<int>(), 3);
  EXPECT_EQ(back["t_ns"].as<int64_t>(), 1'700'000'000'000'000'000);
  EXPECT_TRUE(back["ok"].as<bool>());
  EXPECT_DOUBLE_EQ(back["rmse"]["x"].as<double>(), 0.125);
  EXPECT_TRUE(back["missing"].IsNull());
  EXPECT_TRUE(back["nan"].IsNull());
  EXPECT_EQ(back["text"].as<std::string>(), "a \"quoted\"\nline");
  EXPECT_EQ(back["list"].size(), 2u);
}

TEST(Json, OptionalIsNullWhenEmpty) {
  Json doc;
  doc["a"] = std::optional<double>();
  doc["b"] = std::optional<double>(2.0);
  EXPECT_EQ(doc.dump(0), "{\"a\":null,\"b\":2}");
}

}  // namespace
}  // namespace hvio
