// kinetri campaign: spec validation and case ids (in process), and the command end to end:
// records that match what each case wrote, resume after a kill without redoing finished
// cases, a torn journal line, timeouts, verify cases before `kinetri verify` exists, and
// (built with KINETRI_MPI) an mpirun campaign that merges to the single process's results.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/run_command.hpp"
#include "kinetri/campaign/spec.hpp"
#include "kinetri/cli/number_dispatch.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::read_all;
using testing::run_kinetri;

const fs::path kScenes = fs::path(KINETRI_SOURCE_DIR) / "data" / "scenes";

bool known_number(const std::string& n) {
  return cli::with_number_type(n, []<class T>() { return true; }).has_value();
}

scene::Result<campaign::Spec> parse(const json& j, const fs::path& base = kScenes) {
  return campaign::parse_spec(j.dump(), "spec.json", base, known_number, cli::kNumberNames);
}

/// A scratch directory for one test, removed before and after.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("kinetri-campaign-" + std::to_string(::getpid()) + "-" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

/// A path quoted for the shell. (Built by appending: GCC 12 warns falsely, -Wrestrict, on
/// "'" + s + "'".)
std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

fs::path write(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

/// A 64-disc gas: its generator draws from the seed, so seeds give different runs.
fs::path write_gas64(const fs::path& dir) {
  return write(dir / "gas-64.json", R"({"kinetri_scene": 1, "name": "gas-64", "box": {"width": 1.0, "height": 1.0},
 "generators": [{"type": "gas", "count": 64, "packing_fraction": 0.3, "speed": 1.0, "seed": 1}]})");
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<json> records(const fs::path& p) {
  std::vector<json> out;
  for (const auto& l : lines_of(p)) out.push_back(json::parse(l));
  return out;
}

std::vector<std::string> ids_of(const campaign::Spec& s) {
  std::vector<std::string> ids;
  for (const auto& c : campaign::expand(s)) ids.push_back(c.id);
  return ids;
}

// ---------------------------------------------------------------- the spec, in process

TEST(CampaignSpec, ExpandsInTheDocumentedOrder) {
  const json j = {{"kinetri_campaign", 1},
                  {"name", "t"},
                  {"scenes", {"ring.json", "grid.json"}},
                  {"seeds", {7, 8}},
                  {"numbers", {"double", "mpfr-128"}},
                  {"modes", {"run", "verify"}},
                  {"args", {{"max_events", 100}}},
                  {"repeat", 2}};
  auto s = parse(j);
  ASSERT_TRUE(s) << s.error().format();
  const auto cases = campaign::expand(s.value());
  ASSERT_EQ(cases.size(), 32u);
  std::set<std::string> ids;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    EXPECT_EQ(c.index, i);
    // scenes, then seeds, numbers, modes, repeats: the last varies fastest.
    EXPECT_EQ(c.repeat, i % 2);
    EXPECT_EQ(c.mode, (i / 2) % 2 ? campaign::Mode::verify : campaign::Mode::run);
    EXPECT_EQ(c.number, (i / 4) % 2 ? "mpfr-128" : "double");
    EXPECT_EQ(*c.seed, (i / 8) % 2 ? 8u : 7u);
    EXPECT_EQ(c.scene, i / 16);
    EXPECT_EQ(c.id.size(), 16u);
    ids.insert(c.id);
  }
  EXPECT_EQ(ids.size(), cases.size());
  EXPECT_EQ(s.value().scenes[0].file, kScenes / "ring.json");

  const auto argv = campaign::case_argv(s.value(), cases[3], "/x/cases/id");
  const std::vector<std::string> expected = {"kinetri", "verify", (kScenes / "ring.json").string(), "--number",
                                             "double",  "--report",  "/x/cases/id/summary.json", "--quiet", "--seed", "7",
                                             "--max-events", "100"};
  EXPECT_EQ(argv, expected);
}

TEST(CampaignSpec, IdsDependOnWhatACaseComputesOnly) {
  const json j = {{"kinetri_campaign", 1}, {"name", "t"},          {"scenes", {"ring.json", "grid.json"}},
                  {"seeds", {1, 2}},       {"numbers", {"double"}}, {"args", {{"until", 5}}}};
  auto a = parse(j);
  ASSERT_TRUE(a) << a.error().format();
  const auto ids = ids_of(a.value());

  // Not in the id: the name, the timeout, the spelling of a number, where the files are.
  json k = j;
  k["name"] = "other";
  k["timeout"] = 3;
  k["args"]["until"] = 5.0;
  auto b = parse(k);
  ASSERT_TRUE(b);
  EXPECT_EQ(ids_of(b.value()), ids);
  TempDir tmp("ids");
  fs::copy_file(kScenes / "ring.json", tmp.path / "ring.json");
  fs::copy_file(kScenes / "grid.json", tmp.path / "grid.json");
  auto moved = parse(j, tmp.path);
  ASSERT_TRUE(moved);
  EXPECT_EQ(ids_of(moved.value()), ids);

  // In the id: the arguments, and the scene's content (only that scene's cases change).
  k = j;
  k["args"]["until"] = 4;
  auto c = parse(k);
  ASSERT_TRUE(c);
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_NE(ids_of(c.value())[i], ids[i]);
  write(tmp.path / "grid.json", read_all(kScenes / "grid.json") + "\n");
  auto edited = parse(j, tmp.path);
  ASSERT_TRUE(edited);
  const auto e = ids_of(edited.value());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i < 2) EXPECT_EQ(e[i], ids[i]) << i;  // ring's cases
    else EXPECT_NE(e[i], ids[i]) << i;        // grid's cases
  }
}

TEST(CampaignSpec, BadSpecsNameTheJsonPath) {
  const std::string ok_head = R"({"kinetri_campaign": 1, "name": "t", )";
  const std::string ok_args = R"("args": {"max_events": 10})";
  struct Bad {
    std::string text, path, says;
  };
  const std::vector<Bad> bad = {
      {"", "", "empty file"},
      {"[1]", "", "must be a JSON object"},
      {R"({"kinetri_campaign": 1,)", "line 1, column 24", "invalid JSON"},
      {R"({"name": "t", "scenes": ["ring.json"], )" + ok_args + "}", "kinetri_campaign", "missing"},
      {R"({"kinetri_campaign": 2, "name": "t", "scenes": ["ring.json"], )" + ok_args + "}", "kinetri_campaign",
       "unsupported format version 2"},
      {R"({"kinetri_campaign": 1, "scenes": ["ring.json"], )" + ok_args + "}", "name", "missing"},
      {ok_head + R"("sceens": ["ring.json"], )" + ok_args + "}", "sceens", "did you mean 'scenes'?"},
      {ok_head + ok_args + "}", "scenes", "missing"},
      {ok_head + R"("scenes": [], )" + ok_args + "}", "scenes", "non-empty array"},
      {ok_head + R"("scenes": "ring.json", )" + ok_args + "}", "scenes", "non-empty array"},
      {ok_head + R"("scenes": [3], )" + ok_args + "}", "scenes[0]", "must be a string"},
      {ok_head + R"("scenes": ["ring.json", "nope.json"], )" + ok_args + "}", "scenes[1]", "no such scene file"},
      {ok_head + R"("scenes": ["ring.json", "ring.json"], )" + ok_args + "}", "scenes[1]", "duplicate entry"},
      {ok_head + R"("scenes": ["../bad/negative_radius.json"], )" + ok_args + "}", "scenes[0]",
       "discs[1].r: radius must be positive"},
      {ok_head + R"("scenes": ["ring.json"], "seeds": [1, -1], )" + ok_args + "}", "seeds[1]", "non-negative integer"},
      {ok_head + R"("scenes": ["ring.json"], "seeds": [1.5], )" + ok_args + "}", "seeds[0]", "must be an integer"},
      {ok_head + R"("scenes": ["ring.json"], "numbers": ["double", "quad"], )" + ok_args + "}", "numbers[1]",
       "unknown number type 'quad'"},
      {ok_head + R"("scenes": ["ring.json"], "modes": ["walk"], )" + ok_args + "}", "modes[0]", "unknown mode"},
      {ok_head + R"("scenes": ["ring.json"]})", "args", "missing"},
      {ok_head + R"("scenes": ["ring.json"], "args": {}})", "args", "needs an end"},
      {ok_head + R"("scenes": ["ring.json"], "args": {"max_event": 5}})", "args.max_event", "did you mean 'max_events'?"},
      {ok_head + R"("scenes": ["ring.json"], "args": {"until": -1}})", "args.until", "must be >= 0"},
      {ok_head + R"("scenes": ["ring.json"], "args": {"max_events": 1.5}})", "args.max_events", "must be an integer"},
      {ok_head + R"("scenes": ["ring.json"], "repeat": 0, )" + ok_args + "}", "repeat", "between 1 and"},
      {ok_head + R"("scenes": ["ring.json"], "timeout": 0, )" + ok_args + "}", "timeout", "positive"},
      {ok_head + R"("scenes": ["ring.json"], "args": {"until": 1, "until": 2}})", "", "duplicate key 'until'"},
  };
  for (const Bad& b : bad) {
    auto s = campaign::parse_spec(b.text, "spec.json", kScenes, known_number, cli::kNumberNames);
    ASSERT_FALSE(s) << b.text;
    EXPECT_EQ(s.error().file, "spec.json") << b.text;
    EXPECT_EQ(s.error().path, b.path) << b.text << "\n" << s.error().format();
    EXPECT_NE(s.error().message.find(b.says), std::string::npos) << b.text << "\n" << s.error().format();
  }
}

// ---------------------------------------------------------------- the command

TEST(CampaignCommand, BadSpecOrOptionsExitTwoWithTheFileAndPath) {
  TempDir tmp("bad");
  const fs::path spec = write(tmp.path / "spec.json", R"({"kinetri_campaign": 1, "name": "t", "scenes": ["x.json"],
    "args": {"max_events": 5}})");
  auto r = run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind(spec.string() + ": scenes[0]: no such scene file", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path / "out"));  // nothing is written for a bad spec

  write(tmp.path / "x.json", read_all(kScenes / "ring.json"));
  EXPECT_EQ(run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "out") + " --jobs 0").exit_code, 2);
  EXPECT_EQ(run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "out") + " --timeout -1").exit_code, 2);
  EXPECT_EQ(run_kinetri("campaign " + q(spec)).exit_code, 2);  // --out is required
}

TEST(CampaignCommand, RecordsWhatEachCaseWroteAndResumesWithNothingToDo) {
  TempDir tmp("records");
  write_gas64(tmp.path);
  const json j = {{"kinetri_campaign", 1},
                  {"name", "records"},
                  {"scenes", {"gas-64.json", (kScenes / "ring.json").string()}},
                  {"seeds", {1, 2}},
                  {"args", {{"max_events", 2000}}},
                  {"repeat", 2}};
  const fs::path spec = write(tmp.path / "spec.json", j.dump());
  const fs::path out = tmp.path / "out";
  auto r = run_kinetri("campaign " + q(spec) + " --out " + q(out) + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("median ev/s"), std::string::npos) << r.out;

  auto parsed = campaign::read_spec(spec, known_number, cli::kNumberNames);
  ASSERT_TRUE(parsed);
  const auto cases = campaign::expand(parsed.value());
  ASSERT_EQ(cases.size(), 8u);
  const auto lines = records(out / "results.jsonl");
  ASSERT_EQ(lines.size(), 8u);
  std::map<std::string, std::string> hash_of;  // scene + seed -> event hash
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const json& l = lines[i];
    EXPECT_EQ(l["index"], i);
    EXPECT_EQ(l["id"], cases[i].id);
    EXPECT_EQ(l["status"], "ok");
    EXPECT_EQ(l["exit_code"], 0);
    EXPECT_EQ(l["seed"], *cases[i].seed);
    EXPECT_EQ(l["repeat"], cases[i].repeat);
    // The record copies the case's own summary.
    const json summary = json::parse(read_all(out / "cases" / cases[i].id / "summary.json"));
    EXPECT_EQ(l["event_hash"], summary["event_hash"]);
    EXPECT_EQ(l["events"], summary["events"]);
    EXPECT_EQ(l["max_overlap"], summary["max_overlap"]);
    EXPECT_EQ(summary["seed"], *cases[i].seed);
    EXPECT_LE(l["events"]["total"].get<std::uint64_t>(), 2000u);
    const std::string key = l["scene"].get<std::string>() + " " + l["seed"].dump();
    if (hash_of.count(key)) {
      EXPECT_EQ(hash_of[key], l["event_hash"]) << "repeats differ: " << key;
    }
    hash_of[key] = l["event_hash"];
  }
  // The seed reaches the gas generator: another realization, another event sequence.
  EXPECT_NE(hash_of["gas-64.json 1"], hash_of["gas-64.json 2"]);

  // A case is exactly `kinetri run` with the spec's arguments.
  auto alone = run_kinetri("run " + q(tmp.path / "gas-64.json") + " --seed 2 --max-events 2000 --quiet --out " +
                           q(tmp.path / "alone"));
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_EQ(json::parse(read_all(tmp.path / "alone" / "summary.json"))["event_hash"], hash_of["gas-64.json 2"]);

  const json summary = json::parse(read_all(out / "summary.json"));
  EXPECT_EQ(summary["cases"], 8);
  EXPECT_EQ(summary["status"]["ok"], 8);
  ASSERT_EQ(summary["groups"].size(), 2u);
  for (const json& g : summary["groups"]) {
    EXPECT_EQ(g["cases"], 4);
    EXPECT_EQ(g["ok"], 4);
    EXPECT_EQ(g["repeat_sets"], 2);
    EXPECT_EQ(g["repeat_sets_agreeing"], 2);
    EXPECT_TRUE(g["median_events_per_second"].is_number());
  }
  EXPECT_TRUE(summary["repeat_disagreements"].empty());

  // Resume of a complete campaign: nothing runs, nothing is appended or rewritten.
  std::map<std::string, fs::file_time_type> written;
  for (const auto& c : cases) written[c.id] = fs::last_write_time(out / "cases" / c.id / "summary.json");
  const auto journal = read_all(out / "results.rank-0.jsonl");
  EXPECT_EQ(lines_of(out / "results.rank-0.jsonl").size(), 8u);
  r = run_kinetri("campaign " + q(spec) + " --out " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("8 cases, 8 already complete"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", 0 to run"), std::string::npos) << r.out;
  EXPECT_EQ(read_all(out / "results.rank-0.jsonl"), journal);
  for (const auto& c : cases) EXPECT_EQ(fs::last_write_time(out / "cases" / c.id / "summary.json"), written[c.id]);
  EXPECT_EQ(records(out / "results.jsonl").size(), 8u);
}

TEST(CampaignCommand, ResumesAfterAKillWithoutRedoingFinishedCases) {
  TempDir tmp("kill");
  write_gas64(tmp.path);
  // Six cases of ~50k events (tenths of a second each), one at a time: the campaign is
  // killed (SIGKILL, no chance to clean up) as soon as the first record is in the journal.
  const json j = {{"kinetri_campaign", 1},
                  {"name", "kill"},
                  {"scenes", {"gas-64.json"}},
                  {"seeds", {1, 2, 3, 4, 5, 6}},
                  {"args", {{"max_events", 50000}}}};
  const fs::path spec = write(tmp.path / "spec.json", j.dump());
  const fs::path out = tmp.path / "out", journal = out / "results.rank-0.jsonl";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string log = (tmp.path / "killed.log").string();
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execl(KINETRI_BINARY, "kinetri", "campaign", spec.c_str(), "--out", out.c_str(), "--jobs", "1", nullptr);
    ::_exit(127);
  }
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (std::chrono::steady_clock::now() < give_up) {
    const std::string text = fs::exists(journal) ? read_all(journal) : "";
    if (!text.empty() && text.back() == '\n') break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the campaign ended before it was killed: " << read_all(tmp.path / "killed.log");

  const auto before = records(journal);
  ASSERT_GE(before.size(), 1u);
  ASSERT_LT(before.size(), 6u) << "the kill came too late to test a resume";
  struct Kept {
    fs::file_time_type time;
    std::string content;
  };
  std::map<std::string, Kept> finished;
  for (const json& rec : before) {
    ASSERT_EQ(rec["status"], "ok") << rec.dump();
    const fs::path s = out / "cases" / rec["id"].get<std::string>() / "summary.json";
    finished[rec["id"]] = {fs::last_write_time(s), read_all(s)};
  }

  auto r = run_kinetri("campaign " + q(spec) + " --out " + q(out) + " --jobs 1");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("6 cases, " + std::to_string(before.size()) + " already complete"), std::string::npos) << r.out;
  std::map<std::string, int> count;
  for (const json& rec : records(journal)) ++count[rec["id"]];
  EXPECT_EQ(count.size(), 6u);
  for (const auto& [id, n] : count) EXPECT_EQ(n, 1) << id << " was run " << n << " times";
  for (const auto& [id, kept] : finished) {
    const fs::path s = out / "cases" / id / "summary.json";
    EXPECT_EQ(fs::last_write_time(s), kept.time) << id << " was rewritten";
    EXPECT_EQ(read_all(s), kept.content) << id;
  }
  // An interrupted case's directory was moved aside, not reused or deleted.
  if (fs::exists(out / "attic")) {
    for (const auto& e : fs::directory_iterator(out / "attic")) {
      EXPECT_FALSE(finished.count(e.path().stem().string())) << e.path();
    }
  }
  const auto merged = records(out / "results.jsonl");
  ASSERT_EQ(merged.size(), 6u);
  for (const json& l : merged) EXPECT_EQ(l["status"], "ok");
}

TEST(CampaignCommand, RefusesAJournalAnotherCampaignIsWriting) {
  TempDir tmp("lock");
  const json j = {{"kinetri_campaign", 1}, {"name", "lock"}, {"scenes", {(kScenes / "ring.json").string()}},
                  {"args", {{"max_events", 100}}}};
  const fs::path spec = write(tmp.path / "spec.json", j.dump());
  fs::create_directories(tmp.path / "out");
  const fs::path journal = tmp.path / "out" / "results.rank-0.jsonl";
  const int fd = ::open(journal.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);  // what a running campaign holds
  auto r = run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(journal.string() + ": another campaign is writing this journal"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.path / "out" / "cases"));
  ::close(fd);
  EXPECT_EQ(run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "out")).exit_code, 0);
}

/// Live processes whose command line mentions `text` (zombies have none).
std::vector<pid_t> processes_mentioning(const std::string& text) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmdline = read_all(e.path() / "cmdline");
    if (cmdline.find(text) != std::string::npos) out.push_back(std::stoi(name));
  }
  return out;
}

pid_t start_campaign(const fs::path& spec, const fs::path& out, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execl(KINETRI_BINARY, "kinetri", "campaign", spec.c_str(), "--out", out.c_str(), "--jobs", "1", nullptr);
    ::_exit(127);
  }
  return pid;
}

TEST(CampaignCommand, ACaseDiesWithItsCampaign) {
  TempDir tmp("orphan");
  // One case that would run for hours.
  const json j = {{"kinetri_campaign", 1},
                  {"name", "orphan"},
                  {"scenes", {(kScenes / "gas-1024.json").string()}},
                  {"args", {{"max_events", 1000000000000ull}}}};
  const fs::path spec = write(tmp.path / "spec.json", j.dump());
  const fs::path out = tmp.path / "out";
  const pid_t pid = start_campaign(spec, out, tmp.path / "log");
  ASSERT_GT(pid, 0);
  std::vector<pid_t> cases;
  for (int i = 0; i < 60000 && cases.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    cases = processes_mentioning((out / "cases").string());
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ASSERT_EQ(cases.size(), 1u) << read_all(tmp.path / "log");
  // Without PR_SET_PDEATHSIG the case would go on for hours; with it, it is gone at once
  // (ten seconds is only a bound for a loaded machine).
  bool gone = false;
  for (int i = 0; i < 1000 && !gone; ++i) {
    gone = processes_mentioning((out / "cases").string()).empty();
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "the case outlived its campaign";
  if (!gone) ::kill(cases[0], SIGKILL);
}

TEST(CampaignCommand, ATornLastRecordIsReportedAndItsCaseRunsAgain) {
  TempDir tmp("torn");
  const json j = {{"kinetri_campaign", 1},
                  {"name", "torn"},
                  {"scenes", {(kScenes / "ring.json").string(), (kScenes / "grid.json").string()}},
                  {"numbers", {"double", "long-double"}},
                  {"args", {{"max_events", 500}}}};
  const fs::path spec = write(tmp.path / "spec.json", j.dump());
  const fs::path out = tmp.path / "out", journal = out / "results.rank-0.jsonl";
  ASSERT_EQ(run_kinetri("campaign " + q(spec) + " --out " + q(out) + " --jobs 2 --quiet").exit_code, 0);
  // What a kill in the middle of the last write() leaves: half a line, no newline.
  auto lines = lines_of(journal);
  ASSERT_EQ(lines.size(), 4u);
  const std::string torn_id = json::parse(lines[3])["id"];
  write(journal, lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n" + lines[3].substr(0, lines[3].size() / 2));

  auto r = run_kinetri("campaign " + q(spec) + " --out " + q(out) + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find(journal.string() + ": line 4: unreadable record ignored"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("4 cases, 3 already complete"), std::string::npos) << r.out;
  lines = lines_of(journal);
  ASSERT_EQ(lines.size(), 5u);  // the torn line is kept, and the new record is a line of its own
  EXPECT_EQ(json::parse(lines[4])["id"], torn_id);
  EXPECT_TRUE(fs::exists(out / "attic" / (torn_id + ".1") / "summary.json"));  // the earlier attempt, kept
  const auto merged = records(out / "results.jsonl");
  ASSERT_EQ(merged.size(), 4u);
  for (const json& l : merged) EXPECT_EQ(l["status"], "ok");
}

TEST(CampaignCommand, VerifyCasesRunTheVerifySubcommand) {
  TempDir tmp("verify");
  const json j = {{"kinetri_campaign", 1},
                  {"name", "verify"},
                  {"scenes", {(kScenes / "ring.json").string()}},
                  {"modes", {"run", "verify"}},
                  {"args", {{"max_events", 300}}}};
  const fs::path spec = write(tmp.path / "spec.json", j.dump());
  const fs::path out = tmp.path / "out";
  // Whether this build has `kinetri verify` (issue 8 adds it): its help lists it.
  const std::string help = run_kinetri("--help").out;
  const bool has_verify = help.find("\n  verify ") != std::string::npos;
  ASSERT_NE(help.find("\n  run "), std::string::npos) << help;
  auto r = run_kinetri("campaign " + q(spec) + " --out " + q(out));
  const auto lines = records(out / "results.jsonl");
  ASSERT_EQ(lines.size(), 2u) << r.out << r.err;
  EXPECT_EQ(lines[0]["mode"], "run");
  EXPECT_EQ(lines[0]["status"], "ok");
  EXPECT_EQ(lines[1]["mode"], "verify");
  if (has_verify) {
    EXPECT_TRUE(lines[1]["status"] == "ok" || lines[1]["status"] == "failed") << lines[1].dump();
    return;
  }
  // This build has no `kinetri verify`: the case really ran it, and says so.
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("this kinetri build has no 'verify' subcommand"), std::string::npos) << r.err;
  EXPECT_EQ(lines[1]["status"], "error");
  EXPECT_EQ(lines[1]["exit_code"], 2);
  EXPECT_EQ(lines[1]["message"].get<std::string>().rfind("kinetri verify exited with code 2: ", 0), 0u) << lines[1].dump();
  EXPECT_NE(lines[1]["message"].get<std::string>().find("(this kinetri build has no 'verify' subcommand)"),
            std::string::npos);
  EXPECT_FALSE(lines[1].contains("event_hash"));
  // error is not complete: a resume runs it again, and keeps the first attempt's files.
  r = run_kinetri("campaign " + q(spec) + " --out " + q(out));
  EXPECT_NE(r.out.find("1 to run (1 again after an error or timeout)"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "attic" / (lines[1]["id"].get<std::string>() + ".1") / "output.txt"));
  EXPECT_EQ(lines_of(out / "results.rank-0.jsonl").size(), 3u);
  EXPECT_EQ(records(out / "results.jsonl").size(), 2u);
}

TEST(CampaignCommand, ACaseOverItsTimeoutIsKilled) {
  TempDir tmp("timeout");
  const json j = {{"kinetri_campaign", 1},
                  {"name", "timeout"},
                  {"scenes", {(kScenes / "gas-1024.json").string()}},
                  {"args", {{"max_events", 1000000000000ull}}}};
  const fs::path spec = write(tmp.path / "spec.json", j.dump());
  auto r = run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "out") + " --timeout 0.5");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const auto lines = records(tmp.path / "out" / "results.jsonl");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["status"], "timeout");
  EXPECT_TRUE(lines[0]["exit_code"].is_null());
  EXPECT_NE(lines[0]["message"].get<std::string>().find("timeout of 0.5 s"), std::string::npos);
  EXPECT_GE(lines[0]["exec"]["seconds"].get<double>(), 0.5);
  EXPECT_EQ(json::parse(read_all(tmp.path / "out" / "summary.json"))["status"]["timeout"], 1);
}

TEST(CampaignCommand, TheShippedExampleRuns) {
  const fs::path spec = fs::path(KINETRI_SOURCE_DIR) / "data" / "campaigns" / "example.json";
  auto parsed = campaign::read_spec(spec, known_number, cli::kNumberNames);
  ASSERT_TRUE(parsed) << parsed.error().format();
  const auto ids = ids_of(parsed.value());
  TempDir tmp("example");
  auto dry = run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "out") + " --dry-run");
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  for (const auto& id : ids) EXPECT_NE(dry.out.find(id + "  run  "), std::string::npos) << id << "\n" << dry.out;
  EXPECT_FALSE(fs::exists(tmp.path / "out"));

  auto r = run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "out") + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::cout << r.out;
  const json summary = json::parse(read_all(tmp.path / "out" / "summary.json"));
  EXPECT_EQ(summary["status"]["ok"], ids.size());
  dry = run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "out") + " --dry-run");
  for (const auto& id : ids) EXPECT_NE(dry.out.find(id + "  skip (ok)  "), std::string::npos) << dry.out;
}

#ifdef KINETRI_MPIEXEC
/// The merged outputs without what depends on the clock or on who ran the case.
json timeless(json j) {
  for (const char* k : {"exec", "wall_seconds", "collisions_per_second", "events_per_second"}) j.erase(k);
  if (j.contains("groups"))
    for (json& g : j["groups"]) g.erase("median_events_per_second"), g.erase("median_collisions_per_second");
  return j;
}

TEST(CampaignMpi, TwoRanksMergeToTheSingleProcessResults) {
  TempDir tmp("mpi");
  write_gas64(tmp.path);
  const json j = {{"kinetri_campaign", 1},
                  {"name", "mpi"},
                  {"scenes", {"gas-64.json", (kScenes / "grid.json").string()}},
                  {"seeds", {1, 2, 3}},
                  {"args", {{"max_events", 1000}}},
                  {"repeat", 2}};
  const fs::path spec = write(tmp.path / "spec.json", j.dump());
  auto single = run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "single") + " --jobs 2 --quiet");
  ASSERT_EQ(single.exit_code, 0) << single.out << single.err;

  // mpirun refuses root unless told (CI containers run as root); --oversubscribe lets two
  // ranks run on a machine OpenMPI thinks has fewer slots.
  // Containers often forbid the cross-memory attach OpenMPI uses between ranks on one
  // machine (process_vm_readv fails with EPERM); the campaign's few small messages do not
  // need it. A caller's own settings win (setenv's last argument 0).
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  ::setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", 0);
  const std::string cmd = std::string("'") + KINETRI_MPIEXEC + "' -np 2 --oversubscribe '" + KINETRI_BINARY +
                          "' campaign " + q(spec) + " --out " + q(tmp.path / "mpi") + " --jobs 1 > " +
                          q(tmp.path / "mpi.log") + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_all(tmp.path / "mpi.log");
  std::cout << read_all(tmp.path / "mpi.log");

  const auto a = records(tmp.path / "single" / "results.jsonl"), b = records(tmp.path / "mpi" / "results.jsonl");
  ASSERT_EQ(a.size(), 12u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(timeless(a[i]), timeless(b[i])) << i;
    EXPECT_EQ(b[i]["exec"]["rank"], i % 2) << "rank r takes every other case";
  }
  EXPECT_EQ(timeless(json::parse(read_all(tmp.path / "single" / "summary.json"))),
            timeless(json::parse(read_all(tmp.path / "mpi" / "summary.json"))));
  EXPECT_EQ(lines_of(tmp.path / "mpi" / "results.rank-0.jsonl").size(), 6u);
  EXPECT_EQ(lines_of(tmp.path / "mpi" / "results.rank-1.jsonl").size(), 6u);

  // The single-process campaign resumes the MPI one (and the other way round): same ids.
  auto resumed = run_kinetri("campaign " + q(spec) + " --out " + q(tmp.path / "mpi"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("12 already complete"), std::string::npos) << resumed.out;
}
#endif

}  // namespace
}  // namespace kinetri
