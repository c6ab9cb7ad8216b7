#include "viewer/encode.hpp"

#include "decode.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <random>

namespace apfsim::viewer {
namespace {

TEST(Base64, Rfc4648TestVectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

TEST(Base64, SeededSweepRoundTripsEveryByteValueAndLength) {
  std::mt19937 rng(7);
  for (int n = 0; n < 300; ++n) {
    std::string bytes(static_cast<std::size_t>(n), '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 255);
    EXPECT_EQ(test::unbase64(base64(bytes)), bytes) << "length " << n;
  }
}

TEST(Base64, FloatsDecodeBitForBit) {
  const std::vector<float> v = {0.f, -1.5f, 3.14159274f, 1e-38f, 90112.25f};
  EXPECT_EQ(test::typed<float>(base64_of(v)), v);
  const std::vector<double> d = {0.01, 29.09, 1e300};
  EXPECT_EQ(test::typed<double>(base64_of(d)), d);
}

TEST(JsonForScript, NoClosingTagSurvivesAndTheJsonValueIsUnchanged) {
  const nlohmann::json j = {{"source", "</script><script>alert(1)</script>"}, {"x", "a</b"}, {"m", "<!-- <script>"}};
  const std::string text = json_for_script(j.dump());
  EXPECT_EQ(text.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(text), j);
}

TEST(HtmlEscape, TheFiveCharactersThatMatter) {
  EXPECT_EQ(html_escape("a<b>&\"c\""), "a&lt;b&gt;&amp;&quot;c&quot;");
  EXPECT_EQ(html_escape("s1_wall: modified vs conventional"), "s1_wall: modified vs conventional");
}

}  // namespace
}  // namespace apfsim::viewer
