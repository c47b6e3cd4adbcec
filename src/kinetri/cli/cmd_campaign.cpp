// kinetri campaign: many cases (scenes x seeds x number types x modes x repeats) as
// subprocesses, resumable, on all cores, and across machines under MPI
// (docs/campaigns.md). The campaign itself lives in src/kinetri/campaign/; this file adds
// the options and, when built with KINETRI_MPI, the MPI communicator.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "kinetri/campaign/campaign.hpp"
#include "kinetri/cli/commands.hpp"
#include "kinetri/cli/number_dispatch.hpp"

#ifdef KINETRI_WITH_MPI
#include <mpi.h>
#endif

namespace kinetri::cli {

namespace {

#ifdef KINETRI_WITH_MPI
/// MPI_COMM_WORLD. MPI is initialized only when a launcher started this process
/// (mpirun, mpiexec, srun set these variables): a plain `kinetri campaign` stays a single
/// process and never starts MPI's singleton machinery.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

class MpiComm final : public campaign::Comm {
 public:
  MpiComm() {
    MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm local;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
    MPI_Comm_size(local, &local_size_);
    MPI_Comm_free(&local);
  }
  ~MpiComm() override { MPI_Finalize(); }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int local_size() const override { return local_size_; }
  int min_over_ranks(int v) override {
    int r = v;
    MPI_Allreduce(&v, &r, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return r;
  }
  void broadcast(std::string& s) override {
    unsigned long long n = s.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    s.resize(n);
    // Plans are small (a few bytes per case); one message is enough below 2^31 bytes.
    MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  }

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
};
#endif

}  // namespace

void add_campaign(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<campaign::Options>();
  auto jobs = std::make_shared<unsigned>(0);
  auto timeout = std::make_shared<double>(0);
  auto* cmd = app.add_subcommand(
      "campaign", "Run a campaign of cases (scenes x seeds x numbers x modes); resumable; under mpirun, split over ranks");
  cmd->add_option("spec", opt->spec, "Campaign spec (JSON, docs/campaigns.md)")->required();
  cmd->add_option("--out", opt->out, "Campaign directory: journals, case outputs, merged results")->required();
  cmd->add_option("--jobs", *jobs, "Cases run at once by this process (default: cores / processes on this machine)");
  cmd->add_option("--timeout", *timeout, "Seconds after which a case is killed (status timeout); overrides the spec's");
  cmd->add_flag("--dry-run", opt->dry_run, "List the cases, their ids and what a run would do; run nothing");
  cmd->add_flag("--quiet", opt->quiet, "No line per case (the summary table is still printed)");
  cmd->callback([opt, jobs, timeout, cmd, &app, &exit_code] {
    if (cmd->count("--jobs")) {
      if (*jobs < 1) {
        std::cerr << "kinetri campaign: --jobs must be at least 1 (got " << *jobs << ")\n";
        exit_code = kExitBadInput;
        return;
      }
      opt->jobs = *jobs;
    }
    if (cmd->count("--timeout")) {
      if (!(*timeout > 0) || !std::isfinite(*timeout)) {
        std::cerr << "kinetri campaign: --timeout must be a positive number of seconds (got " << *timeout << ")\n";
        exit_code = kExitBadInput;
        return;
      }
      opt->timeout = *timeout;
    }
    opt->known_number = [](const std::string& name) {
      return with_number_type(name, []<class T>() { return true; }).has_value();
    };
    opt->number_names = kNumberNames;
    opt->has_subcommand = [&app](const std::string& name) {
      try {
        app.get_subcommand(name);
        return true;
      } catch (const CLI::OptionNotFound&) {
        return false;
      }
    };
#ifdef KINETRI_WITH_MPI
    if (launched_by_mpi()) {
      MpiComm comm;
      exit_code = campaign::run_campaign(*opt, comm, std::cout, std::cerr);
      return;
    }
#endif
    campaign::SingleProcess comm;
    exit_code = campaign::run_campaign(*opt, comm, std::cout, std::cerr);
  });
}

}  // namespace kinetri::cli
