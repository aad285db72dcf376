#include "gammarl/nn/conv.hpp"

#include <algorithm>

namespace gammarl::nn {
namespace {
// 2 x multiply-adds of one pass (forward, input gradient or weight gradient).
int64_t pass_flops(const ConvShape& s, int64_t batch) {
  return 2 * batch * s.out_size() * s.in_channels * s.kernel * s.kernel;
}
}  // namespace

ConvLayer::ConvLayer(float* weight, float* bias, float* grad_weight, float* grad_bias,
                     ConvShape shape, Activation activation)
    : weight_(weight),
      bias_(bias),
      grad_weight_(grad_weight),
      grad_bias_(grad_bias),
      shape_(shape),
      activation_(activation) {}

void ConvLayer::forward(const float* input, int64_t batch) {
  torch::NoGradGuard no_grad;
  const ConvShape& s = shape_;
  input_ = input;
  const torch::Tensor x = torch::from_blob(const_cast<float*>(input),
                                           {batch, s.in_channels, s.height, s.width});
  const torch::Tensor w =
      torch::from_blob(weight_, {s.out_channels, s.in_channels, s.kernel, s.kernel});
  const torch::Tensor b = torch::from_blob(bias_, {s.out_channels});
  output_ = at::convolution(x, w, b, {s.stride, s.stride}, {s.padding, s.padding}, {1, 1}, false,
                            {0, 0}, 1)
                .contiguous();
  activate(output_.data_ptr<float>(), output_.numel(), activation_);
  count_product_flops(pass_flops(s, batch));
}

void ConvLayer::backward(float* d_output, int64_t batch, float* d_input) {
  torch::NoGradGuard no_grad;
  const ConvShape& s = shape_;
  mask(d_output, output_.data_ptr<float>(), batch * s.out_size(), activation_);
  const torch::Tensor d_y =
      torch::from_blob(d_output, {batch, s.out_channels, s.out_height(), s.out_width()});
  const torch::Tensor x = torch::from_blob(const_cast<float*>(input_),
                                           {batch, s.in_channels, s.height, s.width});
  const torch::Tensor w =
      torch::from_blob(weight_, {s.out_channels, s.in_channels, s.kernel, s.kernel});
  const auto [d_x, d_w, d_b] = at::convolution_backward(
      d_y, x, w, c10::IntArrayRef{s.out_channels}, {s.stride, s.stride}, {s.padding, s.padding},
      {1, 1}, false, {0, 0}, 1, {d_input != nullptr, true, true});
  std::copy_n(d_w.contiguous().data_ptr<float>(), d_w.numel(), grad_weight_);
  std::copy_n(d_b.contiguous().data_ptr<float>(), d_b.numel(), grad_bias_);
  count_product_flops(pass_flops(s, batch) * (d_input ? 2 : 1));
  if (d_input) std::copy_n(d_x.contiguous().data_ptr<float>(), d_x.numel(), d_input);
}

}  // namespace gammarl::nn
