#include "oms/viewer/replay_report.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "oms/sim/jsonl_log.h"

namespace oms::viewer {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

constexpr const char* kHeader =
    R"({"type":"header","object":"ice-tea","object_lx_m":0.06,"object_ly_m":0.095,"object_lz_m":0.2,)"
    R"("finger_radius_m":0.01,"goal_x_m":0.7,"goal_y_m":-0.12,"goal_yaw_rad":0})";

ReplayLog Read(const std::string& text) {
  std::istringstream in(text);
  return ReadReplayLog(in, "t.jsonl");
}

std::string ReadError(const std::string& text) {
  try {
    Read(text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

std::string Scratch(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("oms_viewer_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// a synthetic run in the simulator's own writer: duration_s at 1 kHz truth, 100 Hz force/finger/estimate,
// 15 fps camera 1 mm off the estimate, an event every 60 s and an alert every 45 s
std::string SyntheticLog(double duration_s) {
  std::ostringstream out;
  sim::JsonlLog log(out);
  log.BeginHeader().Field("object", "ice-tea").Field("object_lx_m", 0.06).Field("object_ly_m", 0.095)
      .Field("object_lz_m", 0.2).Field("finger_radius_m", 0.01).End();
  const int n = static_cast<int>(std::lround(duration_s * 1000));
  for (int k = 1; k <= n; ++k) {
    const double t = k * 1e-3;
    const double x = 0.7 + 0.1 * std::sin(0.05 * t);
    const double yaw = 0.5 * std::sin(0.02 * t);
    log.Begin(t, "truth").Field("x_m", x).Field("y_m", 0.0).Field("yaw_rad", yaw).Field("tilt_rad", 0.0)
        .Field("lift_m", 0.0).Field("contact", true).Field("mode", "sticking").Field("fx_N", 1.0).Field("fy_N", 0.0)
        .Field("fz_N", 0.0).Field("finger_x_m", x - 0.04).Field("finger_y_m", 0.0).Field("finger_z_m", 0.03).End();
    if (k % 10 == 0) {
      log.Begin(t, "force").Field("stamp_s", t).Field("fx_N", 1.0 + 0.5 * std::sin(t)).Field("fy_N", 0.0)
          .Field("fz_N", 0.0).End();
      log.Begin(t, "finger").Field("stamp_s", t).Field("x_m", x - 0.04).Field("y_m", 0.0).Field("z_m", 0.03).End();
      log.Begin(t, "estimate").Field("x_m", x).Field("y_m", 0.0).Field("yaw_rad", yaw).End();
    }
    if (k % 67 == 0) {
      log.Begin(t, "camera").Field("stamp_s", t).Field("x_m", x).Field("y_m", 0.001).Field("yaw_rad", yaw).End();
    }
    if (k % 60000 == 0) log.Begin(t, "event").Field("kind", "displace").Field("dy_m", 0.003).End();
    if (k % 45000 == 0) log.Begin(t, "alert").Field("kind", "perturbation").Field("error_m", 0.004).End();
  }
  return out.str();
}

TEST(ReplayReport, ReadsEveryStreamOfALog) {
  const ReplayLog log = Read(std::string(kHeader) + "\n" +
                             R"({"t":0.001,"stream":"truth","x_m":0.6,"y_m":0.1,"yaw_rad":0.2,"contact":true,"fx_N":1.5})" "\n"
                             R"({"t":0.001,"stream":"force","stamp_s":0.001,"fx_N":1,"fy_N":2,"fz_N":null})" "\n"
                             R"({"t":0.001,"stream":"finger","x_m":0.5,"y_m":0.1,"z_m":0.03})" "\n"
                             R"({"t":0.002,"stream":"camera","stamp_s":0.001,"x_m":0.61,"y_m":0.1,"yaw_rad":0.21})" "\n"
                             R"({"t":0.002,"stream":"estimate","x_m":0.605,"y_m":0.1,"yaw_rad":0.2})" "\n"
                             R"({"t":0.002,"stream":"arm","points_m":[[0,0,0],[0.3,0,0.4],[0.5,0.1,0.03]]})" "\n"
                             R"({"t":0.003,"stream":"event","kind":"displace","dx_m":0.01})" "\n"
                             R"({"t":0.004,"stream":"event","kind":"alert","error_m":0.02})" "\n"
                             R"({"t":0.005,"stream":"alert","kind":"perturbation"})" "\n"
                             R"({"t":0.006,"stream":"someday","q":1})" "\n");
  EXPECT_EQ(log.lines, 11u);
  ASSERT_EQ(log.truth.size(), 1u);
  EXPECT_DOUBLE_EQ(log.truth.Column("x_m")[0], 0.6);
  EXPECT_DOUBLE_EQ(log.truth.Column("yaw_rad")[0], 0.2);
  EXPECT_DOUBLE_EQ(log.truth.Column("contact")[0], 1.0);
  EXPECT_TRUE(std::isnan(log.truth.Column("lift_m")[0]));  // absent: NaN
  EXPECT_DOUBLE_EQ(log.force.Column("fy_N")[0], 2.0);
  EXPECT_TRUE(std::isnan(log.force.Column("fz_N")[0]));  // null: missing
  EXPECT_DOUBLE_EQ(log.camera.Column("stamp_s")[0], 0.001);
  EXPECT_DOUBLE_EQ(log.estimate.Column("x_m")[0], 0.605);
  ASSERT_EQ(log.arm_points_W.size(), 1u);
  EXPECT_DOUBLE_EQ(log.arm_points_W[0][1][2], 0.4);
  ASSERT_EQ(log.events.size(), 1u);
  EXPECT_EQ(log.events[0].kind, "displace");
  ASSERT_EQ(log.alerts.size(), 2u);  // an event of kind "alert" and the alert stream
  EXPECT_EQ(json::parse(log.alerts[0].record_json).at("error_m"), 0.02);
  EXPECT_FALSE(json::parse(log.alerts[1].record_json).contains("stream"));
  EXPECT_THROW(log.truth.Column("nope"), std::invalid_argument);
}

TEST(ReplayReport, OlderHeaderGetsDefaultDimensions) {
  const ReplayLog log = Read(R"({"type":"header","object":"box"})" "\n");
  const json h = json::parse(log.header_json);
  EXPECT_EQ(h.at("object_lx_m"), 0.1);
  EXPECT_EQ(h.at("finger_radius_m"), 0.01);
  EXPECT_EQ(h.at("object_dimensions_assumed"), true);
  const json given = json::parse(Read(std::string(kHeader) + "\n").header_json);
  EXPECT_EQ(given.at("object_ly_m"), 0.095);
  EXPECT_FALSE(given.contains("object_dimensions_assumed"));
}

TEST(ReplayReport, BadLogsGiveOneLineNamingTheProblem) {
  const std::string h = std::string(kHeader) + "\n";
  EXPECT_THAT(ReadError(""), HasSubstr("t.jsonl: empty log (no header record)"));
  EXPECT_THAT(ReadError(R"({"t":0,"stream":"truth"})"), HasSubstr("t.jsonl:1: the first record must be the header"));
  EXPECT_THAT(ReadError(h + "{not json\n"), HasSubstr("t.jsonl:2: not a JSON object: {not json"));
  EXPECT_THAT(ReadError(h + "[1,2]\n"), HasSubstr("t.jsonl:2: not a JSON object"));
  EXPECT_THAT(ReadError(h + R"({"stream":"truth"})"), HasSubstr("t.jsonl:2: a sample needs a finite number \"t\""));
  EXPECT_THAT(ReadError(h + R"({"t":1})"), HasSubstr("t.jsonl:2: a sample needs a string \"stream\""));
  EXPECT_THAT(ReadError(h + R"({"t":1,"stream":"truth","x_m":null,"y_m":0,"yaw_rad":0})"),
              HasSubstr("t.jsonl:2: stream 'truth' needs a finite 'x_m', got null"));
  EXPECT_THAT(ReadError(h + R"({"t":1,"stream":"camera","x_m":0,"y_m":0})"),
              HasSubstr("stream 'camera' needs a finite 'yaw_rad', got nothing"));
  EXPECT_THAT(ReadError(h + R"({"t":1,"stream":"force","fx_N":0,"fy_N":0,"fz_N":"x"})"),
              HasSubstr("'fz_N' is not a finite number: \"x\""));
  EXPECT_THAT(ReadError(h + R"({"t":2,"stream":"finger","x_m":0,"y_m":0})" "\n"
                            R"({"t":1,"stream":"finger","x_m":0,"y_m":0})"),
              HasSubstr("t.jsonl:3: time goes backwards in stream 'finger': 1 s after 2 s"));
  EXPECT_THAT(ReadError(h + R"({"t":1,"stream":"arm","points_m":[[0,0,0],[1,2]]})"),
              HasSubstr("stream 'arm': a point must be [x, y, z] in m, got [1,2]"));
  try {
    ReadReplayLogFile("/nonexistent/run.jsonl");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/run.jsonl: cannot open the log");
  }
}

TEST(ReplayReport, DecimationKeepsEndsAndPeaksWithinBudget) {
  std::vector<double> key(100000, 0.0);
  key[31415] = 7.0;    // a one-sample spike
  key[77777] = -3.0;   // and a dip
  const std::vector<std::size_t> keep = DecimationIndices(key, 1000);
  EXPECT_LE(keep.size(), 1000u);
  EXPECT_GE(keep.size(), 500u);
  EXPECT_EQ(keep.front(), 0u);
  EXPECT_EQ(keep.back(), 99999u);
  for (std::size_t i = 1; i < keep.size(); ++i) EXPECT_LT(keep[i - 1], keep[i]);
  EXPECT_TRUE(std::find(keep.begin(), keep.end(), 31415u) != keep.end());
  EXPECT_TRUE(std::find(keep.begin(), keep.end(), 77777u) != keep.end());
  // a short stream is kept whole
  EXPECT_EQ(DecimationIndices(std::vector<double>(10, 1.0), 10).size(), 10u);
  EXPECT_TRUE(DecimationIndices({}, 10).empty());
  EXPECT_THROW(DecimationIndices(key, 3), std::invalid_argument);
}

TEST(ReplayReport, DecimateNeverDropsEventsOrAlerts) {
  const ReplayLog full = Read(SyntheticLog(100.0));
  ASSERT_EQ(full.truth.size(), 100000u);
  ASSERT_EQ(full.events.size(), 1u);
  ASSERT_EQ(full.alerts.size(), 2u);
  const ReplayLog d = Decimate(full, 500);
  EXPECT_LE(d.truth.size(), 500u);
  EXPECT_LE(d.force.size(), 500u);
  EXPECT_LE(d.camera.size(), 500u);
  EXPECT_EQ(d.truth.logged, 100000u);
  EXPECT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.alerts.size(), 2u);
  EXPECT_DOUBLE_EQ(d.alerts[1].t_s, 90.0);
  EXPECT_DOUBLE_EQ(d.truth.t_s.front(), 0.001);
  EXPECT_DOUBLE_EQ(d.truth.t_s.back(), 100.0);
  // the decimated yaw still reaches the extremes of the full one (min–max per bucket)
  const auto& yaw_full = full.truth.Column("yaw_rad");
  const auto& yaw_d = d.truth.Column("yaw_rad");
  EXPECT_DOUBLE_EQ(*std::max_element(yaw_d.begin(), yaw_d.end()), *std::max_element(yaw_full.begin(), yaw_full.end()));
  EXPECT_THROW(Decimate(full, 2), std::invalid_argument);
}

TEST(ReplayReport, DataJsonHoldsStreamsErrorsAndEveryAlert) {
  const ReplayLog log = Read(SyntheticLog(60.0));
  ReplayReportOptions options;
  options.max_samples_per_stream = 2000;
  const json data = json::parse(ReplayDataJson(log, options));
  EXPECT_EQ(data.at("format"), "oms-replay-1");
  EXPECT_NEAR(data.at("t0").get<double>(), 0.001, 1e-12);
  EXPECT_NEAR(data.at("t1").get<double>(), 60.0, 1e-9);
  EXPECT_LE(data.at("truth").at("x").size(), 2000u);
  EXPECT_EQ(data.at("truth").at("x").size(), data.at("truth").at("t").size());
  EXPECT_EQ(data.at("truth").at("interpolate"), true);
  EXPECT_EQ(data.at("truth").at("contact")[0], 1);
  EXPECT_FALSE(data.at("camera").contains("interpolate"));  // a frame is held until the next arrives
  EXPECT_EQ(data.at("counts").at("truth"), 60000);
  EXPECT_EQ(data.at("kept").at("truth"), data.at("truth").at("t").size());
  EXPECT_EQ(data.at("alerts").size(), 1u);  // 45 s
  EXPECT_EQ(data.at("events").size(), 1u);  // 60 s
  EXPECT_EQ(data.at("alerts")[0].at("t"), 45.0);
  EXPECT_EQ(data.at("alerts")[0].at("kind"), "perturbation");
  // the camera is 1 mm off in y from the estimate and the truth: both errors are 1 mm at every camera frame
  for (const char* which : {"error", "camera_error"}) {
    const json& e = data.at(which);
    ASSERT_GT(e.at("xy_m").size(), 800u) << which;
    for (std::size_t i = 10; i < e.at("xy_m").size(); i += 97) {
      EXPECT_NEAR(e.at("xy_m")[i].get<double>(), 0.001, 2e-6) << which << " " << i;
      EXPECT_NEAR(e.at("yaw_rad")[i].get<double>(), 0.0, 1e-4) << which << " " << i;
    }
  }
}

TEST(ReplayReport, TenMinutesAtOneKilohertzMakeAReportUnder20MB) {
  // the log built in memory (the same content a 10-minute run logs: 600 000 truth samples, 60 000 force, finger and
  // estimate samples, 9 000 camera frames); the bundle stands in at the real one's size
  ReplayLog log = Read(std::string(kHeader) + "\n");
  auto add = [](ReplayStream& s, double t, std::initializer_list<double> values) {
    s.t_s.push_back(t);
    std::size_t k = 0;
    for (const double v : values) s.columns[k++].push_back(v);
    for (; k < s.columns.size(); ++k) s.columns[k].push_back(0.01);
    ++s.logged;
  };
  for (int k = 1; k <= 600000; ++k) {
    const double t = k * 1e-3;
    add(log.truth, t, {0.7 + 0.1 * std::sin(0.05 * t), 0.1 * std::cos(0.03 * t), std::sin(0.01 * t)});
    if (k % 10 == 0) {
      add(log.force, t, {std::sin(t), std::cos(t), 0.1});
      add(log.finger, t, {0.6, 0.0, 0.03});
      add(log.estimate, t, {0.7 + 0.1 * std::sin(0.05 * t), 0.1 * std::cos(0.03 * t), std::sin(0.01 * t)});
    }
    if (k % 67 == 0) add(log.camera, t, {0.7 + 0.1 * std::sin(0.05 * t), 0.1 * std::cos(0.03 * t), 0.0, t});
    if (k % 1000 == 0) log.alerts.push_back({t, "perturbation", R"({"t":)" + std::to_string(t) + "}"});
  }
  const std::string bundle(650000, 'x');
  const std::string html = RenderReplayHtml(log, bundle);
  EXPECT_LT(html.size(), 20u * 1000 * 1000);
  EXPECT_GT(html.size(), bundle.size() + 100000);
  // all 600 alerts are in the page, none decimated
  const std::string open = "<script id=\"oms-data\" type=\"application/json\">";
  const std::size_t begin = html.find(open) + open.size();
  const json data = json::parse(html.substr(begin, html.find("</script>", begin) - begin));
  EXPECT_EQ(data.at("alerts").size(), 600u);
  EXPECT_EQ(data.at("counts").at("truth"), 600000);
  EXPECT_LE(data.at("truth").at("t").size(), ReplayReportOptions{}.max_samples_per_stream);
}

TEST(ReplayReport, HtmlIsSelfContainedAndCannotBeClosedByTheData) {
  const ReplayLog log = Read(R"({"type":"header","object":"</script><b>"})" "\n"
                             R"({"t":1,"stream":"event","kind":"</script>"})" "\n");
  const std::string html = RenderReplayHtml(log, "console.log('viewer');");
  EXPECT_THAT(html, HasSubstr("<title>oms replay — &lt;/script&gt;&lt;b&gt;</title>"));
  EXPECT_THAT(html, HasSubstr("<script>\nconsole.log('viewer');\n</script>"));
  // exactly the two closing tags of the two script elements
  std::size_t closes = 0;
  for (std::size_t at = html.find("</script"); at != std::string::npos; at = html.find("</script", at + 1)) ++closes;
  EXPECT_EQ(closes, 2u);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_THROW(RenderReplayHtml(log, "  \n"), std::invalid_argument);
  EXPECT_THROW(RenderReplayHtml(log, "var s = '</SCRIPT>';"), std::invalid_argument);
}

TEST(ReplayReport, MissingBundleFailsWithOneClearLineAndWritesNothing) {
  const std::string log_path = Scratch("run.jsonl");
  {
    std::ofstream(log_path) << kHeader << "\n";
  }
  const std::string html = Scratch("run.html");
  std::filesystem::remove(html);
  try {
    WriteReplayReport(log_path, html, Scratch("no-bundle.js"));
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("viewer bundle not built: run scripts/install-web.sh (no "));
  }
  EXPECT_FALSE(std::filesystem::exists(html));
  // with a bundle: the file, and no .partial left
  const std::string bundle = Scratch("bundle.js");
  {
    std::ofstream(bundle) << "document.body.dataset.ready = '1';";
  }
  const ReplayReportSummary s = WriteReplayReport(log_path, html, bundle);
  EXPECT_TRUE(std::filesystem::exists(html));
  EXPECT_EQ(std::filesystem::file_size(html), s.html_bytes);
  EXPECT_EQ(s.log_lines, 1u);
  EXPECT_FALSE(std::filesystem::exists(html + ".partial"));
}

TEST(ReplayReport, AtomicWriteToAMissingDirectoryThrows) {
  EXPECT_THROW(WriteFileAtomically("/nonexistent/dir/r.html", "x"), std::runtime_error);
  const std::string path = Scratch("atomic.txt");
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, "second");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "second");
}

TEST(ReplayReport, DefaultBundlePathFollowsTheEnvironment) {
  ::setenv("OMS_VIEWER_BUNDLE", "/opt/x/viewer.js", 1);
  EXPECT_EQ(DefaultViewerBundlePath(), "/opt/x/viewer.js");
  ::unsetenv("OMS_VIEWER_BUNDLE");
  EXPECT_THAT(DefaultViewerBundlePath(), HasSubstr("share/oms/viewer.js"));
}

}  // namespace
}  // namespace oms::viewer
