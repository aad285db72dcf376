#include "gammarl/nn/categorical.hpp"

namespace gammarl::nn {

torch::Tensor categorical_log_prob(const torch::Tensor& logits, const torch::Tensor& actions) {
  return torch::log_softmax(logits, -1).gather(1, actions.unsqueeze(1)).squeeze(1);
}

torch::Tensor categorical_entropy(const torch::Tensor& logits) {
  const torch::Tensor log_p = torch::log_softmax(logits, -1);
  return -(log_p.exp() * log_p).sum(-1);
}

void categorical_sample(const torch::Tensor& logits, Rng& rng, std::span<int64_t> actions, std::span<float> log_probs,
                        bool greedy) {
  const torch::Tensor log_p = torch::log_softmax(logits.to(torch::kFloat32), -1).contiguous();
  const int64_t rows = log_p.size(0), n = log_p.size(1);
  const float* lp = log_p.data_ptr<float>();
  for (int64_t r = 0; r < rows; ++r) {
    const float* row = lp + r * n;
    int64_t chosen = n - 1;
    if (greedy) {
      chosen = 0;
      for (int64_t a = 1; a < n; ++a)
        if (row[a] > row[chosen]) chosen = a;
    } else {
      const double u = rng.uniform();
      double cumulative = 0.0;
      for (int64_t a = 0; a < n; ++a) {
        const double p = std::exp(static_cast<double>(row[a]));
        if (p > 0.0) chosen = a;  // rounding may leave u above the total: take the last possible action
        cumulative += p;
        if (u < cumulative) break;
      }
    }
    actions[r] = chosen;
    log_probs[r] = row[chosen];
  }
}

}  // namespace gammarl::nn
