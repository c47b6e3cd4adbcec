// kinetri verify, trade and extremes from the command line: exit codes, the report's
// fields, reproduction commands that reproduce, certified mode, and bad
// input named clearly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli/run_command.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;
const fs::path kData = fs::path(KINETRI_SOURCE_DIR) / "data";

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("kinetri-verify-" + std::to_string(::getpid()) + "-" + name);
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(VerifyCommand, CleanSceneExitsZeroWithEveryField) {
  const fs::path report = temp("default.json");
  const auto r =
      testing::run_kinetri("verify '" + (kData / "scenes" / "default.json").string() +
                           "' --max-events 400 --oracle-every 100 --report '" + report.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = read_json(report);
  for (const char* key :
       {"events_checked", "predicates", "flip_roots", "collision_times", "wall_times", "order_inversions",
        "oracle_mismatches", "contact_edge_violations", "overlaps", "energy_balance_error", "worst"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"checked", "wrong_sign"}) EXPECT_TRUE(j["predicates"].contains(key)) << key;
  for (const char* key : {"checked", "max_rel_error", "missed", "spurious"})
    EXPECT_TRUE(j["flip_roots"].contains(key)) << key;
  for (const char* key : {"checked", "max_rel_error"}) {
    EXPECT_TRUE(j["collision_times"].contains(key)) << key;
    EXPECT_TRUE(j["wall_times"].contains(key)) << key;
  }
  EXPECT_EQ(j["events_checked"], 400);
  EXPECT_GE(j["oracle_checks"].get<int>(), 4);
  EXPECT_TRUE(j["broken"].empty());
  EXPECT_TRUE(j.contains("baseline"));
  fs::remove(report);
}

TEST(VerifyCommand, SummaryPrintsTheMovingWallFiguresOfTheReport) {
  // A shaken box: the summary carries the report's moving_walls object, figure for figure.
  const fs::path report = temp("seed-vertical.json");
  const auto r = testing::run_kinetri("verify '" + (kData / "scenes" / "seed-vertical.json").string() +
                                      "' --max-events 150 --oracle-every 50 --no-baseline --report '" +
                                      report.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json m = read_json(report)["moving_walls"];
  const auto n = [&](const char* key) { return std::to_string(m[key].get<std::uint64_t>()); };
  EXPECT_GT(m["overlap_checks"].get<std::uint64_t>(), 0u) << m.dump();
  EXPECT_GT(m["claims_checked"].get<std::uint64_t>(), 0u) << m.dump();
  for (const std::string& line :
       {"  moving walls    overlaps " + n("overlaps") + " in " + n("overlap_checks") + " gap checks (" +
            n("overlaps_undecided") + " undecided, max depth ",
        "), claims " + n("claims_checked") + " checked (" + n("claims_undecided") + " undecided)\n",
        "                  order " + n("order_compared") + " comparisons with an enclosure (" +
            n("order_undecided") + " undecided), " + n("order_unchecked") + " pops unchecked\n"})
    EXPECT_NE(r.out.find(line), std::string::npos) << "missing: " << line << "\nin:\n" << r.out;
  fs::remove(report);
  // Static walls: no such line.
  const auto s = testing::run_kinetri("verify '" + (kData / "scenes" / "default.json").string() +
                                      "' --max-events 100 --no-baseline --report '" + report.string() + "'");
  EXPECT_EQ(s.exit_code, 0) << s.out << s.err;
  EXPECT_NE(s.out.find("  state checks    "), std::string::npos) << s.out;
  EXPECT_EQ(s.out.find("moving walls"), std::string::npos) << s.out;
  fs::remove(report);
}

TEST(VerifyCommand, BrokenInvariantExitsOneAndItsCommandReproducesIt) {
  // The exactly co-circular grid: double's signs of zero are noise (a finding).
  const fs::path scene = kData / "extremes" / "cocircular-grid.json";
  const fs::path report = temp("grid.json");
  const auto r = testing::run_kinetri("verify '" + scene.string() +
                                      "' --max-events 400 --no-baseline --report '" + report.string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const nlohmann::json j = read_json(report);
  ASSERT_FALSE(j["broken"].empty());
  ASSERT_FALSE(j["worst"].empty());
  const nlohmann::json first = j["worst"][0];
  EXPECT_TRUE(first["violation"].get<bool>());
  const std::string cmd = first["command"].get<std::string>();
  ASSERT_EQ(cmd.rfind("kinetri verify ", 0), 0u) << cmd;
  // Rerun it (relative scene path from the source directory): the same finding at the
  // same event, now the last one of the run.
  const fs::path again = temp("grid-again.json");
  const auto r2 = testing::run_kinetri(cmd.substr(8) + " --no-baseline --report '" + again.string() + "'");
  EXPECT_EQ(r2.exit_code, 1) << r2.out << r2.err;
  const nlohmann::json j2 = read_json(again);
  bool same = false;
  for (const auto& f : j2["worst"])
    same =
        same || (f["event"] == first["event"] && f["what"] == first["what"] && f["discs"] == first["discs"]);
  EXPECT_TRUE(same) << first.dump() << "\n" << j2["worst"].dump();
  fs::remove(report);
  fs::remove(again);
}

TEST(VerifyCommand, CertifiedIsAcceptedAndUnknownNamesAreBadInput) {
  const std::string scene = "'" + (kData / "scenes" / "ring.json").string() + "'";
  const fs::path report = temp("verify-certified.json");
  const auto c = testing::run_kinetri("verify " + scene + " --max-events 200 --number certified --report '" +
                                      report.string() + "'");
  // Accepted (exit 0 clean, 1 broken; whether it is clean is certified_verify_test's).
  EXPECT_TRUE(c.exit_code == 0 || c.exit_code == 1) << c.out << c.err;
  const nlohmann::json j = read_json(report);
  EXPECT_EQ(j["number"], "certified");
  EXPECT_EQ(j["events_checked"], 200) << j.dump();
  fs::remove(report);
  const auto u =
      testing::run_kinetri("verify " + scene + " --max-events 10 --number float64 --report /dev/null");
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_NE(u.err.find("unknown number type 'float64'"), std::string::npos) << u.err;
  const auto b = testing::run_kinetri("verify '" + (kData / "bad" / "negative_radius.json").string() + "'");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("discs[1].r"), std::string::npos) << b.err;
}

TEST(TradeCommand, TableJsonAndPlot) {
  const fs::path report = temp("trade.json"), svg = temp("trade.svg");
  const auto r =
      testing::run_kinetri("trade '" + (kData / "scenes" / "ring.json").string() +
                           "' --numbers double,certified,long-double,mpfr-100 --max-events 300 --report '" +
                           report.string() + "' --svg '" + svg.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("events/s"), std::string::npos) << r.out;
  const nlohmann::json j = read_json(report);
  ASSERT_EQ(j["rows"].size(), 4u);
  EXPECT_EQ(j["rows"][0]["number"], "double");
  EXPECT_EQ(j["rows"][0]["slowdown_vs_double"], 1.0);
  EXPECT_EQ(j["rows"][1]["number"], "certified");
  for (int i : {0, 1, 2, 3}) {
    const auto& row = j["rows"][i];
    EXPECT_EQ(row["status"], "ok") << row.dump();
    for (const char* key : {"events_per_second", "wrong_signs", "order_inversions", "max_root_error",
                            "energy_balance_error", "max_overlap"})
      EXPECT_TRUE(row.contains(key)) << key;
  }
  // More bits, smaller errors.
  EXPECT_LT(j["rows"][3]["max_root_error"].get<double>(), j["rows"][0]["max_root_error"].get<double>());
  const std::string pic = testing::read_all(svg);
  EXPECT_NE(pic.find("<svg"), std::string::npos);
  EXPECT_NE(pic.find("long-double"), std::string::npos);
  fs::remove(report);
  fs::remove(svg);
}

TEST(ExtremesCommand, CasesByTypePassedOrBroken) {
  const fs::path report = temp("extremes.json");
  const auto r =
      testing::run_kinetri("extremes --dir '" + (kData / "extremes").string() +
                           "' --cases 'newtons|grazing' --numbers double,certified --max-events 300 "
                           "--report '" +
                           report.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = read_json(report);
  ASSERT_EQ(j["cases"].size(), 2u);
  for (const auto& c : j["cases"]) {
    ASSERT_EQ(c["runs"].size(), 2u);
    const std::string status = c["runs"][0]["status"];
    EXPECT_TRUE(status == "passed" || status == "broken") << status;
    EXPECT_EQ(c["runs"][0]["broken"].empty(), status == "passed");
    const std::string certified = c["runs"][1]["status"];
    EXPECT_TRUE(certified == "passed" || certified == "broken") << c["runs"][1].dump();
  }
  const auto bad = testing::run_kinetri("extremes --dir /nonexistent-kinetri-dir");
  EXPECT_EQ(bad.exit_code, 2);
  fs::remove(report);
}

}  // namespace
}  // namespace kinetri
