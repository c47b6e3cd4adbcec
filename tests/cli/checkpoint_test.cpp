// `kinetri run --checkpoint-every` and `--resume`: a run killed with SIGKILL at random
// moments and resumed each time ends with the event hash, the final state (state_hash:
// every bit of the engine), energy.csv and final.svg of the uninterrupted run; SIGTERM
// and SIGINT write a final checkpoint and exit 3; corrupt, truncated and foreign
// checkpoints are refused with exit 2 and a message naming the file, and nothing is
// changed. The kill moments are random (the seed is printed): the property holds at
// every moment, so no moment may make it fail.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <regex>
#include <thread>

#include "cli/run_command.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;
const fs::path kScenes = fs::path(KINETRI_SOURCE_DIR) / "data" / "scenes";

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("kinetri-checkpoint-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  return d;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

std::string field(const fs::path& dir, const std::string& key) {
  std::smatch m;
  const std::string s = testing::read_all(dir / "summary.json");
  return std::regex_search(s, m, std::regex("\"" + key + "\": \"?([^\",\n]*)\"?")) ? m[1].str() : "";
}

/// kinetri with `args` as a child process (output discarded); returns its pid.
pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(KINETRI_BINARY));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(KINETRI_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Exit code, or 128 + signal.
int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Waits until `file` exists or the child has exited; true if it exists.
bool wait_for_file(const fs::path& file, pid_t pid) {
  for (int k = 0; k < 20000; ++k) {
    if (fs::exists(file)) return true;
    int status;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "the run exited (status " << status << ") before writing " << file;
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return fs::exists(file);
}

struct Reference {
  std::string event_hash, state_hash, events, energy, svg;
};

Reference reference_of(const fs::path& dir) {
  return {field(dir, "event_hash"), field(dir, "state_hash"), field(dir, "total"),
          testing::read_all(dir / "energy.csv"), testing::read_all(dir / "final.svg")};
}

void expect_same(const Reference& a, const Reference& b) {
  EXPECT_FALSE(a.event_hash.empty());
  EXPECT_FALSE(a.state_hash.empty());
  EXPECT_EQ(a.event_hash, b.event_hash);
  EXPECT_EQ(a.state_hash, b.state_hash);
  EXPECT_EQ(a.events, b.events);
  EXPECT_TRUE(a.energy == b.energy) << "energy.csv differs";
  EXPECT_GT(a.energy.size(), 100u);
  EXPECT_TRUE(a.svg == b.svg) << "final.svg differs";
}

// Runs `args` uninterrupted, then again killed with SIGKILL at random moments and
// resumed each time; compares the two.
void kill_and_resume(const std::string& name, const std::vector<std::string>& args, int kills) {
  const fs::path ref = temp_dir(name + "-ref"), dir = temp_dir(name + "-killed");
  std::vector<std::string> a = args;
  a.insert(a.end(), {"--quiet", "--out", ref.string()});
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(wait_for(spawn(a)), 0);
  const double ref_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Reference want = reference_of(ref);

  std::random_device rd;
  const unsigned seed = rd();
  std::mt19937 rng(seed);
  // Kill moments spread over the run's length on this machine, so that they land on it.
  const int max_delay_ms = std::max(1, static_cast<int>(1000 * ref_seconds / (kills + 1)));
  std::printf("[ %s ] uninterrupted run %.2f s; kill seed %u, delays up to %d ms\n", name.c_str(),
              ref_seconds, seed, max_delay_ms);
  a = args;
  a.insert(a.end(), {"--quiet", "--checkpoint-every", "0.05", "--out", dir.string()});
  pid_t pid = spawn(a);
  int killed = 0, resumes = 0, code = -1;
  for (;;) {
    if (!wait_for_file(dir / "checkpoint", pid)) return;
    const int delay = std::uniform_int_distribution<int>(0, max_delay_ms)(rng);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay));
    ::kill(pid, SIGKILL);
    code = wait_for(pid);
    if (code != 128 + SIGKILL) break;  // it finished first
    if (testing::read_all(dir / "checkpoint").find("\"complete\": true") != std::string::npos) {
      code = 0;  // killed after its last write: finished (a resume would be refused)
      break;
    }
    ++killed;
    std::printf("[ %s ] killed after %d ms\n", name.c_str(), delay);
    if (killed == kills) {
      code = wait_for(spawn({"run", "--resume", dir.string(), "--quiet"}));
      ++resumes;
      break;
    }
    pid = spawn({"run", "--resume", dir.string(), "--quiet", "--checkpoint-every", "0.05"});
    ++resumes;
  }
  ASSERT_EQ(code, 0);
  std::printf("[ %s ] %d kills, %d resumes\n", name.c_str(), killed, resumes);
  EXPECT_GE(killed, 1) << "no kill landed before the run finished";
  expect_same(want, reference_of(dir));
  EXPECT_EQ(field(dir, "complete"), "true");
  EXPECT_FALSE(fs::exists(dir / "energy.csv.partial"));
  fs::remove_all(ref);
  fs::remove_all(dir);
}

TEST(Checkpoint, KilledAndResumedDefaultSceneDouble) {
  kill_and_resume("default", {"run", (kScenes / "default.json").string(), "--until", "3"}, 4);
}

TEST(Checkpoint, KilledAndResumedShakenFrictionalLongDouble) {
  // seed-shear: gravity, friction with spins, the TC model, a shaken floor and ceiling,
  // sliding side walls.
  kill_and_resume(
      "shear",
      {"run", (kScenes / "seed-shear.json").string(), "--max-events", "40000", "--number", "long-double"}, 3);
}

TEST(Checkpoint, KilledAndResumedFloat128AndMpfr) {
  kill_and_resume("float128",
                  {"run", (kScenes / "default.json").string(), "--until", "0.25", "--number", "float128"}, 2);
  kill_and_resume("mpfr",
                  {"run", (kScenes / "default.json").string(), "--until", "0.12", "--number", "mpfr-100"}, 2);
}

TEST(Checkpoint, CheckpointingChangesNothing) {
  const fs::path plain = temp_dir("plain"), with = temp_dir("with");
  const std::string scene = q(kScenes / "default.json");
  ASSERT_EQ(testing::run_kinetri("run " + scene + " --until 0.5 --quiet --out " + q(plain)).exit_code, 0);
  ASSERT_EQ(
      testing::run_kinetri("run " + scene + " --until 0.5 --quiet --checkpoint-every 0 --out " + q(with))
          .exit_code,
      0);
  expect_same(reference_of(plain), reference_of(with));
  EXPECT_EQ(field(plain, "complete"), "true");
  // A finished run's checkpoint is marked complete: resuming it is refused.
  const testing::CommandResult r = testing::run_kinetri("run --resume " + q(with));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((with / "checkpoint").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("complete"), std::string::npos) << r.err;
  fs::remove_all(plain);
  fs::remove_all(with);
}

// SIGTERM / SIGINT: a final checkpoint, summary.json marked incomplete, exit 3. The run
// stops between events, after N of them: its state is the state of an uninterrupted run
// with --max-events N (compared), and so is the state of the resumed run when it is
// stopped again after N2 events.
Reference stopped_reference(const fs::path& dir, const std::string& events) {
  const testing::CommandResult r =
      testing::run_kinetri("run " + q(kScenes / "default.json") + " --until 1000 --quiet --max-events " +
                           events + " --out " + q(dir));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return reference_of(dir);
}

void stop_and_resume(int sig, const std::string& name) {
  const fs::path dir = temp_dir(name), ref = temp_dir(name + "-ref");
  const std::string scene = (kScenes / "default.json").string();
  // No --checkpoint-every: the signal alone writes the checkpoint. A run that would take
  // hours, under way once energy.csv.partial exists.
  pid_t pid = spawn({"run", scene, "--until", "1000", "--quiet", "--out", dir.string()});
  ASSERT_TRUE(wait_for_file(dir / "energy.csv.partial", pid));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(pid, sig);
  ASSERT_EQ(wait_for(pid), 3);
  EXPECT_TRUE(fs::exists(dir / "checkpoint"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint.tmp"));
  EXPECT_EQ(field(dir, "complete"), "false");
  EXPECT_EQ(field(dir, "stop_reason"), "interrupted");
  EXPECT_EQ(field(dir, "interrupted_by"), sig == SIGINT ? "SIGINT" : "SIGTERM");
  EXPECT_TRUE(fs::exists(dir / "energy.csv.partial"));
  EXPECT_FALSE(fs::exists(dir / "energy.csv"));
  const Reference first = reference_of(dir);
  Reference want = stopped_reference(ref, first.events);
  EXPECT_EQ(first.event_hash, want.event_hash);
  EXPECT_EQ(first.state_hash, want.state_hash);
  // The uninterrupted run's log has one more row, the last state; the rest is the same.
  const std::string partial = testing::read_all(dir / "energy.csv.partial");
  EXPECT_EQ(partial, want.energy.substr(0, partial.size()));
  EXPECT_EQ(std::count(want.energy.begin() + partial.size(), want.energy.end(), '\n'), 1);

  // Resumed, stopped again once it has written a checkpoint of its own.
  const std::string before = testing::read_all(dir / "checkpoint");
  pid = spawn({"run", "--resume", dir.string(), "--quiet", "--checkpoint-every", "0.02"});
  for (int k = 0; k < 20000 && testing::read_all(dir / "checkpoint") == before; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, sig);
  ASSERT_EQ(wait_for(pid), 3);
  const Reference second = reference_of(dir);
  EXPECT_GT(std::stoull(second.events), std::stoull(first.events));
  EXPECT_EQ(field(dir, "resumes"), "1");
  fs::remove_all(ref);
  want = stopped_reference(ref, second.events);
  EXPECT_EQ(second.event_hash, want.event_hash);
  EXPECT_EQ(second.state_hash, want.state_hash);
  const std::string partial2 = testing::read_all(dir / "energy.csv.partial");
  EXPECT_EQ(partial2, want.energy.substr(0, partial2.size()));
  fs::remove_all(ref);
  fs::remove_all(dir);
}

TEST(Checkpoint, SigtermWritesAFinalCheckpoint) { stop_and_resume(SIGTERM, "sigterm"); }
TEST(Checkpoint, SigintWritesAFinalCheckpoint) { stop_and_resume(SIGINT, "sigint"); }

TEST(Checkpoint, BadCheckpointsAreRefusedAndLeftAlone) {
  // A checkpoint of an unfinished run: a long run killed once its first checkpoint exists.
  const fs::path base = temp_dir("bad-base");
  fs::create_directories(base);
  const fs::path scene = base / "scene.json";
  fs::copy_file(kScenes / "default.json", scene);
  const fs::path good = base / "run";
  const pid_t pid = spawn({"run", scene.string(), "--until", "1000", "--quiet", "--checkpoint-every", "0.05",
                           "--out", good.string()});
  ASSERT_TRUE(wait_for_file(good / "checkpoint", pid));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(pid, SIGKILL);
  wait_for(pid);
  const std::string bytes = testing::read_all(good / "checkpoint");
  ASSERT_GT(bytes.size(), 100u);

  int n = 0;
  auto refused = [&](const std::string& what, const std::function<void(const fs::path&)>& spoil,
                     const std::string& flags, const std::string& expect) {
    SCOPED_TRACE(what);
    const fs::path dir = base / ("case-" + std::to_string(n++));
    fs::copy(good, dir);
    spoil(dir);
    const std::string before = testing::read_all(dir / "checkpoint");
    const std::string energy = testing::read_all(dir / "energy.csv.partial");
    const testing::CommandResult r = testing::run_kinetri("run --resume " + q(dir) + " " + flags);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    if (fs::exists(dir / "checkpoint")) {
      if (flags.find("--until") == std::string::npos) {  // a flag's message names the flag instead
        EXPECT_NE(r.err.find((dir / "checkpoint").string()), std::string::npos) << r.err;
      }
      EXPECT_TRUE(testing::read_all(dir / "checkpoint") == before) << "the checkpoint was changed";
    }
    EXPECT_TRUE(testing::read_all(dir / "energy.csv.partial") == energy) << "energy.csv.partial was changed";
    EXPECT_FALSE(fs::exists(dir / "summary.json"));
  };
  auto write = [](const fs::path& file, const std::string& content) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << content;
  };
  refused(
      "a flipped byte",
      [&](const fs::path& d) {
        std::string b = bytes;
        b[b.size() / 2] = static_cast<char>(b[b.size() / 2] ^ 1);
        write(d / "checkpoint", b);
      },
      "", "checksum mismatch");
  refused(
      "truncated", [&](const fs::path& d) { write(d / "checkpoint", bytes.substr(0, bytes.size() - 100)); },
      "", "truncated");
  refused(
      "bad magic", [&](const fs::path& d) { write(d / "checkpoint", "{\"not\": \"a checkpoint\"}\n"); }, "",
      "bad magic");
  refused(
      "another format version",
      [&](const fs::path& d) {
        std::string b = bytes;
        b[8] = 7;
        write(d / "checkpoint", b);
      },
      "", "format version 7");
  refused(
      "another number type", [](const fs::path&) {}, "--number long-double",
      "a checkpoint of a double run; --number long-double cannot resume it");
  refused(
      "missing", [](const fs::path& d) { fs::remove(d / "checkpoint"); }, "", "cannot read the checkpoint");
  refused(
      "energy log cut short", [](const fs::path& d) { fs::resize_file(d / "energy.csv.partial", 10); }, "",
      "energy.csv.partial: cannot continue the energy log");
  refused(
      "flags that the checkpoint sets", [](const fs::path&) {}, "--until 5", "--until cannot be given");
  // The scene file changed after the run started (last: it spoils the shared scene).
  refused(
      "another scene", [&](const fs::path&) { std::ofstream(scene, std::ios::app) << "\n"; }, "",
      "has changed since the run started");
  fs::remove_all(base);
}

}  // namespace
}  // namespace kinetri
