// Shared by kinetri verify, trade and extremes: one verification run of a scene on a
// named number type, through the common number dispatch (number_dispatch.hpp); "certified"
// is the double engine in certified mode.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "kinetri/scene/scene.hpp"
#include "verify/report.hpp"

namespace kinetri::cli {

struct VerifyCase {
  std::string number = "double";
  double until = std::numeric_limits<double>::infinity();
  std::uint64_t max_events = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t oracle_every = 10000;
  std::size_t worst = 10;
  bool baseline = true;
  std::string command;  // prefix of the reproduction commands
};

struct CaseResult {
  enum class Status { ok, unknown_number, unavailable, unsupported } status = Status::ok;
  std::string message;  // why not ok
  verify::VerifyReport report;
};

/// Runs the verification; never throws for bad input (the status says what went wrong).
CaseResult run_verify_case(const scene::Scene& scene, const VerifyCase& c);

/// Splits "a,b,c" (empty items dropped).
std::vector<std::string> split_list(const std::string& s);

/// The reproduction command prefix for a scene file, number, seed and options.
std::string verify_command(const std::string& scene_file, const std::string& number,
                           const std::optional<std::uint64_t>& seed, double until,
                           std::uint64_t oracle_every);

/// "1.2e-16" style, or "-" for a negative value (not measured).
std::string short_number(double x);

}  // namespace kinetri::cli
