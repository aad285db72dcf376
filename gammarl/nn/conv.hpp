#pragma once
// A 2-D convolution followed by the activation, for the hand-written fast paths, on memory
// owned elsewhere (LibTorch's Conv2d layout: weight out x in x k x k, activations NCHW).
//
// The convolution itself runs through LibTorch's ATen operators (at::convolution and
// at::convolution_backward: oneDNN's JIT-compiled direct convolutions on this CPU), called
// directly, without autograd: two operator calls per layer and step, whose dispatch is
// microseconds against milliseconds of arithmetic. Measured, an im2col + OpenBLAS sgemm
// version of the same layer made a Tetris training step 1.6x slower than LibTorch's own
// path (packing the im2col matrix, zeroing the products' outputs, col2im: docs/benchmarks.md),
// so the convolutions are the one place the fast path keeps LibTorch's kernels.
#include <torch/torch.h>

#include <cstdint>

#include "gammarl/nn/kernels.hpp"

namespace gammarl::nn {

struct ConvShape {
  int64_t in_channels = 1, height = 1, width = 1;  // input
  int64_t out_channels = 1, kernel = 3, stride = 1, padding = 1;
  int64_t out_height() const { return (height + 2 * padding - kernel) / stride + 1; }
  int64_t out_width() const { return (width + 2 * padding - kernel) / stride + 1; }
  int64_t out_size() const { return out_channels * out_height() * out_width(); }  // per sample
  int64_t in_size() const { return in_channels * height * width; }
};

class ConvLayer {
 public:
  ConvLayer(float* weight, float* bias, float* grad_weight, float* grad_bias, ConvShape shape,
            Activation activation);

  // input NCHW (batch x in_size), kept (not copied) for backward(); output NCHW, activated.
  void forward(const float* input, int64_t batch);
  const float* output() const { return output_.data_ptr<float>(); }
  const ConvShape& shape() const { return shape_; }

  // d_output: with respect to the activated output of the last forward() (overwritten: it is
  // masked in place). Writes the weight and bias gradients, and d_input (NCHW) if not null.
  void backward(float* d_output, int64_t batch, float* d_input);

 private:
  float *weight_, *bias_, *grad_weight_, *grad_bias_;
  ConvShape shape_;
  Activation activation_;
  const float* input_ = nullptr;
  torch::Tensor output_;
};

}  // namespace gammarl::nn
