#pragma once
// Which BLAS LibTorch is running on. Debian picks libblas.so.3 through the alternatives
// system; if it resolves to the reference BLAS (netlib) instead of OpenBLAS, every matrix
// product is ~15x slower. This header keeps <torch/torch.h> out of its users.
#include <string>

namespace gammarl::nn {

// Runs a small LibTorch matrix product (so the BLAS is loaded), then returns the resolved
// path of the libblas.so.3 mapped into this process, or "" if none is mapped.
std::string loaded_blas_library();

// True for the reference (netlib) BLAS, e.g. /usr/lib/x86_64-linux-gnu/blas/libblas.so.3.
bool is_reference_blas(const std::string& path);

// OpenBLAS's kernel name: openblas_kernel() in core/build_info.hpp.

}  // namespace gammarl::nn
