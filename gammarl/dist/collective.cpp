#include "gammarl/dist/collective.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <memory>
#include <string_view>

#include "gammarl/core/error.hpp"

namespace gammarl::dist {
namespace {

class SoloCollective final : public Collective {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void sum(std::span<float>) override {}
  void sum(std::span<double>) override {}
  std::vector<std::string> gather(const std::string& bytes) override { return {bytes}; }
  std::string broadcast(const std::string& bytes) override { return bytes; }
  void barrier() override {}
  [[noreturn]] void abort(int code) override { std::exit(code); }
};

const char* variable(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? value : nullptr;
}

// The number of ranks the launcher started, from its environment: Open MPI's mpirun, MPICH
// and PMI-1/2 launchers (hydra, srun --mpi=pmi2) say it; PMIx (srun --mpi=pmix) names only the
// rank, and Slurm the step's task count. 1: not launched as MPI ranks; 0: launched, count
// unknown (MPI is started to ask).
int launched_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* value = variable(name)) return std::atoi(value);
  if (variable("PMIX_RANK") || variable("PMI_RANK")) {
    if (const char* tasks = variable("SLURM_STEP_NUM_TASKS")) return std::atoi(tasks);
    return 0;
  }
  return 1;
}

bool started = false;

}  // namespace

#ifdef GAMMARL_WITH_MPI
std::unique_ptr<Collective> make_mpi_collective();  // dist/mpi_collective.cpp
std::string mpi_library_version();                  // dist/mpi_collective.cpp
std::string mpi_library() { return mpi_library_version(); }
#else
std::string mpi_library() { return "none"; }
#endif

bool launched_with_several_ranks() { return launched_size() != 1; }

bool world_started() { return started; }

Collective& solo_process() {
  static SoloCollective solo;
  return solo;
}

Collective& world() {
  if (!launched_with_several_ranks()) return solo_process();
#ifdef GAMMARL_WITH_MPI
  static const std::unique_ptr<Collective> mpi = make_mpi_collective();
  started = true;
  if (mpi->size() == 1) return solo_process();  // a launcher's single rank
  return *mpi;
#else
  throw UsageError(fmt::format(
      "started as one of {} MPI ranks, but this gammarl was built without MPI: install "
      "libopenmpi-dev and build again (cmake finds it), or run without mpirun",
      launched_size() > 0 ? std::to_string(launched_size()) : std::string("several")));
#endif
}

}  // namespace gammarl::dist
