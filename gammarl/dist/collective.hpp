#pragma once
// The processes that train one run together (data-parallel PPO over MPI, docs/cluster.md),
// or just this one. Everything the trainer and PPO exchange between ranks goes through this
// interface, so that only gammarl/dist/mpi_collective.cpp includes <mpi.h> and a build
// without MPI still builds and runs.
//
// Every reduction is deterministic and gives bit-identical results on every rank: the values
// are gathered at rank 0, summed there in rank order, and the sum is broadcast. (MPI_Allreduce
// promises neither: its summation order may depend on the algorithm and on the rank.) That is
// what keeps the ranks' parameters identical and a resumed multi-rank run equal to an
// uninterrupted one.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace gammarl::dist {

class Collective {
 public:
  virtual ~Collective() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool solo() const { return size() == 1; }

  // In place: values[i] becomes the sum over ranks of values[i], in rank order.
  virtual void sum(std::span<float> values) = 0;
  virtual void sum(std::span<double> values) = 0;
  double sum(double value) {
    sum(std::span<double>(&value, 1));
    return value;
  }
  // Rank 0 gets every rank's bytes in rank order; the other ranks get an empty vector.
  virtual std::vector<std::string> gather(const std::string& bytes) = 0;
  // Rank 0's bytes, on every rank.
  virtual std::string broadcast(const std::string& bytes) = 0;
  virtual void barrier() = 0;
  // Ends every rank's process with `code` (an error on one rank must not leave the others
  // waiting in a collective call forever).
  [[noreturn]] virtual void abort(int code) = 0;
};

// The collective of this process: the MPI world when gammarl was started by mpirun (or
// srun) with more than one rank, otherwise a group of one. Started on first use; MPI is
// finalised at exit. Throws UsageError when launched with several ranks by a gammarl built
// without MPI.
Collective& world();

// A group of one, for code that is never distributed.
Collective& solo_process();

// The MPI library gammarl was built with ("none" without MPI), for --version.
std::string mpi_library();

// Whether the process was launched as one of several MPI ranks, or as an MPI rank of a count
// the environment does not say (read from the launcher's environment; starts nothing).
bool launched_with_several_ranks();

// Whether world() has started MPI in this process (an error path may then abort every rank;
// before that, starting MPI there could wait for ranks that never start it).
bool world_started();

}  // namespace gammarl::dist
