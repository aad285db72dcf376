#include "gammarl/nn/blas.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <fstream>

namespace gammarl::nn {

std::string loaded_blas_library() {
  // A product big enough that LibTorch calls sgemm rather than its own small-matrix path.
  const torch::Tensor a = torch::ones({64, 64});
  volatile float sink = torch::mm(a, a).sum().item<float>();
  (void)sink;
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    // libblas.so.3 is the interface LibTorch links against; the alternatives system decides
    // which implementation's file it is.
    if (std::filesystem::path(path).filename().string().rfind("libblas.so", 0) != 0) continue;
    std::error_code error;
    const auto resolved = std::filesystem::canonical(path, error);
    return error ? path : resolved.string();
  }
  return "";
}

bool is_reference_blas(const std::string& path) {
  // Debian installs the reference implementation in .../blas/ and OpenBLAS in
  // .../openblas-pthread/ (or openblas-openmp, openblas-serial).
  return path.find("/blas/libblas.so") != std::string::npos;
}

}  // namespace gammarl::nn
