// The campaign journal: DIR/results.rank-<R>.jsonl, one JSON record per finished case,
// appended by process R only. A record is written with one write() and fsync'd, so a
// campaign killed at any moment leaves complete lines and at most one incomplete last
// line, which a resume reports and ignores (its case runs again). Journals are never
// truncated or rewritten; results.jsonl and summary.json are derived from them.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace kinetri::campaign {

std::filesystem::path journal_path(const std::filesystem::path& dir, int rank);

/// ok and failed are outcomes of the case itself and are kept on resume; error and
/// timeout (the case could not be run to its end) are run again.
bool is_complete(const std::string& status);

class Journal {
 public:
  /// Opens (creating) the journal of `rank` in `dir` for appending and takes an exclusive
  /// lock on it, so two campaigns cannot write one journal at once. A last line without
  /// its newline (a killed write) gets one, so that it stays a line of its own. Returns
  /// nullopt and sets `error` on failure.
  static std::optional<Journal> open(const std::filesystem::path& dir, int rank, std::string& error);

  Journal(Journal&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)) { o.fd_ = -1; }
  Journal& operator=(Journal&&) = delete;
  Journal(const Journal&) = delete;
  ~Journal();

  /// Appends record.dump() + "\n" with a single write() and fsyncs; returns "" or a message.
  [[nodiscard]] std::string append(const nlohmann::json& record);

  const std::filesystem::path& path() const { return path_; }

 private:
  Journal(int fd, std::filesystem::path p) : fd_(fd), path_(std::move(p)) {}
  int fd_ = -1;
  std::filesystem::path path_;
};

struct JournalContents {
  std::vector<nlohmann::json> records;  // every well-formed record, journals in rank order
  std::vector<std::string> warnings;    // "FILE: line N: ..." for each line ignored
};

/// Reads every results.rank-*.jsonl in `dir`. A record is well formed when it is a JSON
/// object with string "id" and "status".
JournalContents read_journals(const std::filesystem::path& dir);

}  // namespace kinetri::campaign
