#include "rfidslam/viz/report.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "rfidslam/core/errors.hpp"
#include "viz_test_support.hpp"

namespace rfidslam::viz {
namespace {

using testing::read_file;
using testing::TempDir;

Report sample_report() {
  return {
      "Demo <1>",
      {{"World", {Paragraph{"a & b"}, Image{"map.png", "the map"}}},
       {"Numbers", {Table{{"metric", "value"}, {{"ATE", "0.4"}, {"<x>", "\"q\""}}, "errors"}}}}};
}

TEST(HtmlEscape, EscapesMarkup) {
  EXPECT_EQ(html_escape("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
}

TEST(ReportHtml, HoldsTitleSectionsTablesImagesAndTheCheck) {
  const std::string html = report_html(sample_report());
  EXPECT_NE(html.find("<title>Demo &lt;1&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<h2>World</h2>"), std::string::npos);
  EXPECT_NE(html.find("<p>a &amp; b</p>"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"map.png\" alt=\"the map\">"), std::string::npos);
  EXPECT_NE(html.find("<td>&lt;x&gt;</td><td>&quot;q&quot;</td>"), std::string::npos);
  EXPECT_NE(html.find("naturalWidth > 0"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // self-contained
  EXPECT_EQ(report_images(sample_report()), (std::vector<std::string>{"map.png"}));
}

TEST(WriteReport, RequiresImagesNextToIt) {
  const TempDir dir;
  EXPECT_THROW(write_report(dir / "report.html", sample_report()), IoError);
  EXPECT_FALSE(std::filesystem::exists(dir / "report.html"));
  std::ofstream(dir / "map.png") << "x";
  write_report(dir / "report.html", sample_report());
  EXPECT_EQ(read_file(dir / "report.html"), report_html(sample_report()));
}

TEST(WriteReport, RejectsPathsOutsideItsFolder) {
  const TempDir dir;
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "x.png") << "x";
  const Report up{"t", {{"s", {Image{"../x.png", ""}}}}};
  EXPECT_THROW(write_report(dir / "sub" / "report.html", up), IoError);
  const Report absolute{"t", {{"s", {Image{(dir / "x.png").string(), ""}}}}};
  EXPECT_THROW(write_report(dir / "report.html", absolute), IoError);
}

}  // namespace
}  // namespace rfidslam::viz
