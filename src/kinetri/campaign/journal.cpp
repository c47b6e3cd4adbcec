#include "kinetri/campaign/journal.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace kinetri::campaign {

std::filesystem::path journal_path(const std::filesystem::path& dir, int rank) {
  return dir / ("results.rank-" + std::to_string(rank) + ".jsonl");
}

bool is_complete(const std::string& status) { return status == "ok" || status == "failed"; }

std::optional<Journal> Journal::open(const std::filesystem::path& dir, int rank, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = dir.string() + ": cannot create directory: " + ec.message();
    return std::nullopt;
  }
  const std::filesystem::path p = journal_path(dir, rank);
  const int fd = ::open(p.c_str(), O_RDWR | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = p.string() + ": cannot open for appending: " + std::strerror(errno);
    return std::nullopt;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    error = p.string() + (errno == EWOULDBLOCK ? ": another campaign is writing this journal (it holds its lock)"
                                               : std::string(": cannot lock: ") + std::strerror(errno));
    ::close(fd);
    return std::nullopt;
  }
  struct stat st {};
  char last = '\n';
  if (::fstat(fd, &st) == 0 && st.st_size > 0 && ::pread(fd, &last, 1, st.st_size - 1) == 1 && last != '\n') {
    // A killed write left a partial line: end it, so the next record starts a line of
    // its own. The partial line itself is kept (journals are never cut) and reported.
    if (::write(fd, "\n", 1) != 1 || ::fsync(fd) != 0) {
      error = p.string() + ": cannot append: " + std::strerror(errno);
      ::close(fd);
      return std::nullopt;
    }
  }
  return Journal(fd, p);
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

std::string Journal::append(const nlohmann::json& record) {
  const std::string line = record.dump() + "\n";
  // One write(): O_APPEND puts it at the end as a unit, and a kill can at worst cut it
  // short, never interleave it with another record.
  const ssize_t n = ::write(fd_, line.data(), line.size());
  if (n != static_cast<ssize_t>(line.size()))
    return path_.string() + ": cannot append a record: " +
           (n < 0 ? std::string(std::strerror(errno)) : "short write (" + std::to_string(n) + " bytes)");
  if (::fsync(fd_) != 0) return path_.string() + ": fsync failed: " + std::strerror(errno);
  return {};
}

JournalContents read_journals(const std::filesystem::path& dir) {
  JournalContents out;
  std::vector<std::pair<long long, std::filesystem::path>> files;
  static const std::regex name_re(R"(results\.rank-([0-9]{1,9})\.jsonl)");
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, name_re)) files.emplace_back(std::stoll(m[1]), e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& [rank, path] : files) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    std::size_t line_no = 0;
    for (std::size_t pos = 0; pos < text.size();) {
      const std::size_t nl = text.find('\n', pos);
      const bool terminated = nl != std::string::npos;
      const std::string line = text.substr(pos, terminated ? nl - pos : std::string::npos);
      pos = terminated ? nl + 1 : text.size();
      ++line_no;
      if (line.empty()) continue;
      const std::string where = path.string() + ": line " + std::to_string(line_no) + ": ";
      if (!terminated) {
        out.warnings.push_back(where + "incomplete last line ignored (a campaign killed while writing it)");
        continue;
      }
      nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object() || !j.contains("id") || !j["id"].is_string() || !j.contains("status") ||
          !j["status"].is_string()) {
        out.warnings.push_back(where + "unreadable record ignored (a campaign killed while writing it leaves one)");
        continue;
      }
      out.records.push_back(std::move(j));
    }
  }
  return out;
}

}  // namespace kinetri::campaign
