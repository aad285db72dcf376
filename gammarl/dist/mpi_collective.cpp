// The MPI implementation of dist::Collective (built when CMake finds MPI).
#include <mpi.h>

#include <fmt/format.h>

#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>

#include "gammarl/dist/collective.hpp"

namespace gammarl::dist {
namespace {

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(rc, text, &length);
  throw std::runtime_error(fmt::format("{} failed: {}", what, std::string(text, length)));
}

template <typename T>
MPI_Datatype type_of();
template <>
MPI_Datatype type_of<float>() { return MPI_FLOAT; }
template <>
MPI_Datatype type_of<double>() { return MPI_DOUBLE; }

class MpiCollective final : public Collective {
 public:
  MpiCollective() {
    int provided = 0;
    // Only the main thread calls MPI (environment and BLAS threads never do).
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    if (provided < MPI_THREAD_FUNNELED)
      throw std::runtime_error("the MPI library does not support MPI_THREAD_FUNNELED");
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    std::atexit([] {
      int finalized = 0;
      MPI_Finalized(&finalized);
      if (!finalized) MPI_Finalize();
    });
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void sum(std::span<float> values) override { ordered_sum(values); }
  void sum(std::span<double> values) override { ordered_sum(values); }

  std::vector<std::string> gather(const std::string& bytes) override {
    int length = count_of(bytes.size(), "gather");
    std::vector<int> lengths(static_cast<size_t>(size_));
    check(MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD),
          "MPI_Gather");
    std::vector<int> offsets(static_cast<size_t>(size_), 0);
    std::string all;
    if (rank_ == 0) {
      int64_t total = 0;
      for (int r = 0; r < size_; ++r) offsets[r] = static_cast<int>(total), total += lengths[r];
      count_of(static_cast<size_t>(total), "gather");
      all.resize(static_cast<size_t>(total));
    }
    check(MPI_Gatherv(bytes.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(),
                      MPI_CHAR, 0, MPI_COMM_WORLD),
          "MPI_Gatherv");
    std::vector<std::string> out;
    if (rank_ == 0)
      for (int r = 0; r < size_; ++r) out.push_back(all.substr(offsets[r], lengths[r]));
    return out;
  }

  std::string broadcast(const std::string& bytes) override {
    int length = count_of(bytes.size(), "broadcast");
    check(MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
    std::string out = rank_ == 0 ? bytes : std::string(static_cast<size_t>(length), '\0');
    check(MPI_Bcast(out.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
    return out;
  }

  void barrier() override { check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier"); }
  [[noreturn]] void abort(int code) override {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);
  }

 private:
  // Gather at rank 0, sum in rank order, broadcast: the same bits on every rank, and the
  // same bits from run to run.
  template <typename T>
  void ordered_sum(std::span<T> values) {
    const int n = count_of(values.size() * static_cast<size_t>(size_), "sum") / size_;
    if (rank_ == 0) buffer_<T>().resize(static_cast<size_t>(n) * static_cast<size_t>(size_));
    check(MPI_Gather(values.data(), n, type_of<T>(), buffer_<T>().data(), n, type_of<T>(), 0,
                     MPI_COMM_WORLD),
          "MPI_Gather");
    if (rank_ == 0) {
      const std::vector<T>& all = buffer_<T>();
      for (int i = 0; i < n; ++i) {
        T s = all[static_cast<size_t>(i)];
        for (int r = 1; r < size_; ++r) s += all[static_cast<size_t>(r) * n + i];
        values[static_cast<size_t>(i)] = s;
      }
    }
    check(MPI_Bcast(values.data(), n, type_of<T>(), 0, MPI_COMM_WORLD), "MPI_Bcast");
  }
  template <typename T>
  std::vector<T>& buffer_() {
    if constexpr (std::is_same_v<T, float>) return float_buffer_;
    else return double_buffer_;
  }

  // MPI counts are ints: a larger message is an error, not an overflow.
  static int count_of(size_t n, const char* what) {
    if (n > static_cast<size_t>(std::numeric_limits<int>::max()))
      throw std::runtime_error(fmt::format("MPI {}: {} elements exceed MPI's int counts", what, n));
    return static_cast<int>(n);
  }

  int rank_ = 0, size_ = 1;
  std::vector<float> float_buffer_;
  std::vector<double> double_buffer_;
};

}  // namespace

std::unique_ptr<Collective> make_mpi_collective() { return std::make_unique<MpiCollective>(); }

std::string mpi_library_version() {  // callable before MPI_Init
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string version(text, static_cast<size_t>(length));
  if (const size_t end = version.find_first_of(",\n"); end != std::string::npos)
    version.resize(end);  // "Open MPI v4.1.4, package: ...": the first part
  return version;
}

}  // namespace gammarl::dist
