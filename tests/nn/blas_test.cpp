#include "gammarl/nn/blas.hpp"

#include <gtest/gtest.h>

namespace gammarl::nn {
namespace {

// LibTorch on the reference BLAS is ~15x slower: fail loudly if that is what got loaded.
TEST(Blas, LibTorchRunsOnOpenBlasNotTheReferenceBlas) {
  const std::string library = loaded_blas_library();
  ASSERT_FALSE(library.empty()) << "no libblas.so.3 mapped after a LibTorch matrix product";
  EXPECT_FALSE(is_reference_blas(library))
      << "LibTorch loaded the reference BLAS " << library
      << ": install libopenblas0-pthread (scripts/setup.sh) or fix `update-alternatives --config "
         "libblas.so.3-x86_64-linux-gnu`";
  EXPECT_NE(library.find("openblas"), std::string::npos) << library;
}

TEST(Blas, RecognisesDebiansReferenceBlasPath) {
  EXPECT_TRUE(is_reference_blas("/usr/lib/x86_64-linux-gnu/blas/libblas.so.3.11.0"));
  EXPECT_FALSE(is_reference_blas("/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3"));
}

}  // namespace
}  // namespace gammarl::nn
