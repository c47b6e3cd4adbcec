#include "kinetri/cli/verify_common.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "kinetri/cli/number_dispatch.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "verify/shadow_verifier.hpp"

namespace kinetri::cli {

CaseResult run_verify_case(const scene::Scene& s, const VerifyCase& c) {
  CaseResult out;
  verify::RunSpec spec;
  spec.until = c.until;
  spec.max_events = c.max_events;
  spec.baseline = c.baseline;
  spec.options.oracle_every = c.oracle_every;
  spec.options.worst = c.worst;
  spec.options.command = c.command;
  try {
    kinetic::EngineConfig config = kinetic::engine_config(s);
    // "certified" runs the double engine in certified mode (docs/certified.md); periodic
    // scenes (the torus and the cylinder) are verified on the images shifted exactly by
    // the periods (verify/periodic_checks.hpp) in every mode, certified included, whose
    // filter and exact fallback use the same images (docs/periodic.md, "Certified mode").
    config.certified = is_certified_number(c.number);
    const auto r = with_number_type(c.number, [&]<class T>() { return verify::verify_run<T>(config, spec); });
    if (!r) {
      out.status = CaseResult::Status::unknown_number;
      out.message = "unknown number type '" + c.number + "' (known: " + kNumberNames + ")";
      return out;
    }
    out.report = *r;
  } catch (const kinetic::UnsupportedScene& e) {
    out.status = CaseResult::Status::unsupported;
    out.message = e.what();
  } catch (const std::invalid_argument& e) {
    out.status = CaseResult::Status::unsupported;
    out.message = std::string("cannot verify: ") + e.what();
  }
  return out;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string verify_command(const std::string& scene_file, const std::string& number,
                           const std::optional<std::uint64_t>& seed, double until,
                           std::uint64_t oracle_every) {
  std::ostringstream cmd;
  // Quoted for a shell when the path needs it.
  const bool plain =
      scene_file.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./-+=") ==
      std::string::npos;
  cmd << "kinetri verify " << (plain ? scene_file : "'" + scene_file + "'") << " --number " << number;
  if (seed) cmd << " --seed " << *seed;
  if (std::isfinite(until)) cmd << " --until " << until;
  cmd << " --oracle-every " << oracle_every;
  return cmd.str();
}

std::string short_number(double x) {
  if (x < 0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", x);
  return buf;
}

}  // namespace kinetri::cli
