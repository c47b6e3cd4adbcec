#include "kinetri/campaign/runner.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace kinetri::campaign {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Running {
  const Case* c = nullptr;
  pid_t pid = -1;
  Clock::time_point start;
  bool timed_out = false;
  fs::path dir;
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A case's output in one line (its non-empty lines joined by " / "): kinetri says what
/// went wrong in a line or two.
std::string output_line(const fs::path& log) {
  std::istringstream in(read_file(log));
  std::string line, out;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r"), e = line.find_last_not_of(" \t\r");
    if (b == std::string::npos) continue;
    out += (out.empty() ? "" : " / ") + line.substr(b, e + 1 - b);
  }
  if (out.empty()) return "(no output)";
  if (out.size() > 400) out = out.substr(0, 397) + "...";
  return out;
}

/// Moves dir/cases/<id> (an earlier attempt that has no record) to dir/attic/<id>.<k>.
std::string move_aside(const fs::path& dir, const std::string& id) {
  const fs::path case_dir = dir / "cases" / id;
  std::error_code ec;
  if (!fs::exists(case_dir, ec)) return {};
  const fs::path attic = dir / "attic";
  fs::create_directories(attic, ec);
  if (ec) return attic.string() + ": cannot create directory: " + ec.message();
  for (unsigned k = 1;; ++k) {
    const fs::path to = attic / (id + "." + std::to_string(k));
    if (fs::exists(to, ec)) continue;
    fs::rename(case_dir, to, ec);
    if (ec) return case_dir.string() + ": cannot move an earlier attempt to " + to.string() + ": " + ec.message();
    return {};
  }
}

pid_t launch(const std::string& exe, const std::vector<std::string>& args, const fs::path& log, std::string& error) {
  // Everything the child needs is built before fork(): between fork and exec only
  // async-signal-safe calls are allowed.
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log_s = log.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    error = std::string("cannot start a case: fork failed: ") + std::strerror(errno);
    return -1;
  }
  if (pid == 0) {
    // Die with the campaign: a killed campaign must not leave cases writing into
    // directories its resume will reuse. (Checked after setting: the parent may be gone.)
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    const int fd = ::open(log_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (fd < 0 || in < 0 || ::dup2(fd, 1) < 0 || ::dup2(fd, 2) < 0 || ::dup2(in, 0) < 0) ::_exit(126);
    ::execv(exe.c_str(), argv.data());
    static const char msg[] = "kinetri campaign: cannot execute the kinetri binary\n";
    [[maybe_unused]] const auto n = ::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  return pid;
}

json finish(const Spec& spec, const Running& r, int status, const RunnerOptions& opt) {
  const double seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
  json rec = case_fields(spec, *r.c);
  const std::string mode = mode_name(r.c->mode);
  const fs::path summary_file = r.dir / "summary.json";
  std::optional<json> summary;
  if (fs::exists(summary_file)) {
    json j = json::parse(read_file(summary_file), nullptr, false);
    if (!j.is_discarded() && j.is_object()) summary = std::move(j);
  }
  std::string st, message;
  rec["exit_code"] = nullptr;
  if (r.timed_out) {
    st = "timeout";
    message = "killed after the timeout of " + shortest(*opt.timeout) + " s";
  } else if (WIFSIGNALED(status)) {
    st = "error";
    rec["signal"] = WTERMSIG(status);
    message = "kinetri " + mode + " was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
              strsignal(WTERMSIG(status)) + ")";
  } else {
    const int code = WEXITSTATUS(status);
    rec["exit_code"] = code;
    if ((code == 0 || code == 1) && summary) {
      st = code == 0 ? "ok" : "failed";
      if (code == 1)
        message = summary->contains("error") && (*summary)["error"].is_string() ? (*summary)["error"].get<std::string>()
                                                                                : output_line(r.dir / "output.txt");
    } else if (code == 0 || code == 1) {
      st = "error";
      message = "kinetri " + mode + " exited with code " + std::to_string(code) + " but wrote no readable " +
                summary_file.string();
    } else {
      st = "error";
      message = "kinetri " + mode + " exited with code " + std::to_string(code) + ": " + output_line(r.dir / "output.txt");
    }
  }
  rec["status"] = st;
  if (!message.empty()) rec["message"] = message;
  if (summary && (st == "ok" || st == "failed"))
    for (const char* f : kSummaryFields)
      if (summary->contains(f)) rec[f] = (*summary)[f];
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  rec["exec"] = {{"rank", opt.rank}, {"host", opt.host}, {"seconds", seconds}, {"finished_at", now}};
  return rec;
}

}  // namespace

std::string run_cases(const Spec& spec, const std::vector<const Case*>& cases, const RunnerOptions& opt,
                      const OnFinished& on_finished) {
  // An ignored SIGCHLD would make the kernel reap the cases before we read their status.
  struct sigaction old_chld {};
  ::sigaction(SIGCHLD, nullptr, &old_chld);
  const bool restore = old_chld.sa_handler == SIG_IGN;
  if (restore) {
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    ::sigaction(SIGCHLD, &dfl, nullptr);
  }
  std::vector<Running> running;
  std::size_t next = 0;
  std::string error;
  auto stop_all = [&] {
    for (auto& r : running) ::kill(r.pid, SIGKILL);
    for (auto& r : running) {
      int status = 0;
      while (::waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
    running.clear();
  };
  auto sleep_for = std::chrono::microseconds(500);
  while (error.empty() && (next < cases.size() || !running.empty())) {
    while (error.empty() && running.size() < std::max(1u, opt.jobs) && next < cases.size()) {
      const Case* c = cases[next++];
      if (std::string e = move_aside(opt.dir, c->id); !e.empty()) {
        error = e;
        break;
      }
      Running r;
      r.c = c;
      r.dir = opt.dir / "cases" / c->id;
      std::error_code ec;
      fs::create_directories(r.dir, ec);
      if (ec) {
        error = r.dir.string() + ": cannot create directory: " + ec.message();
        break;
      }
      r.start = Clock::now();
      r.pid = launch(opt.executable, case_argv(spec, *c, r.dir), r.dir / "output.txt", error);
      if (r.pid > 0) running.push_back(std::move(r));
    }
    bool changed = false;
    for (std::size_t i = 0; i < running.size() && error.empty();) {
      Running& r = running[i];
      int status = 0;
      const pid_t w = ::waitpid(r.pid, &status, WNOHANG);
      if (w == 0) {
        if (opt.timeout && !r.timed_out &&
            std::chrono::duration<double>(Clock::now() - r.start).count() > *opt.timeout) {
          ::kill(r.pid, SIGKILL);
          r.timed_out = true;
        }
        ++i;
        continue;
      }
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) {
        error = "lost track of a case's process (waitpid: " + std::string(std::strerror(errno)) + ")";
        break;
      }
      json rec = finish(spec, r, status, opt);
      const Case& c = *r.c;
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      changed = true;
      error = on_finished(c, std::move(rec));
    }
    if (!error.empty()) break;
    // Poll: cases last milliseconds to hours; start fast after a change, back off to 20 ms.
    if (changed) sleep_for = std::chrono::microseconds(500);
    else {
      std::this_thread::sleep_for(sleep_for);
      sleep_for = std::min<std::chrono::microseconds>(sleep_for * 2, std::chrono::milliseconds(20));
    }
  }
  stop_all();
  if (restore) ::sigaction(SIGCHLD, &old_chld, nullptr);
  return error;
}

}  // namespace kinetri::campaign
