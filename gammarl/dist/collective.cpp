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

// The launchers' environment: Open MPI's mpirun, then MPICH / PMI (srun, hydra).
int launched_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* value = std::getenv(name); value != nullptr && *value != '\0')
      return std::atoi(value);
  return 1;
}

}  // namespace

#ifdef GAMMARL_WITH_MPI
std::unique_ptr<Collective> make_mpi_collective();  // dist/mpi_collective.cpp
std::string mpi_library_version();                  // dist/mpi_collective.cpp
std::string mpi_library() { return mpi_library_version(); }
#else
std::string mpi_library() { return "none"; }
#endif

bool launched_with_several_ranks() { return launched_size() > 1; }

Collective& solo_process() {
  static SoloCollective solo;
  return solo;
}

Collective& world() {
  if (!launched_with_several_ranks()) return solo_process();
#ifdef GAMMARL_WITH_MPI
  static const std::unique_ptr<Collective> mpi = make_mpi_collective();
  return *mpi;
#else
  throw UsageError(fmt::format(
      "started as one of {} MPI ranks, but this gammarl was built without MPI: install "
      "libopenmpi-dev and build again (cmake finds it), or run without mpirun",
      launched_size()));
#endif
}

}  // namespace gammarl::dist
