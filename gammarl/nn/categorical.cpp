#include "gammarl/nn/categorical.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gammarl::nn {

torch::Tensor categorical_log_prob(const torch::Tensor& logits, const torch::Tensor& actions) {
  return torch::log_softmax(logits, -1).gather(1, actions.unsqueeze(1)).squeeze(1);
}

torch::Tensor categorical_entropy(const torch::Tensor& logits) {
  const torch::Tensor log_p = torch::log_softmax(logits, -1);
  return -(log_p.exp() * log_p).sum(-1);
}

void categorical_sample(const float* logits, int64_t rows, int64_t n, Rng& rng,
                        std::span<int64_t> actions, std::span<float> log_probs, bool greedy) {
  thread_local std::vector<double> row;  // reused: this runs every environment step
  row.resize(static_cast<size_t>(n));
  for (int64_t r = 0; r < rows; ++r) {
    const float* l = logits + r * n;
    const double top = *std::max_element(l, l + n);
    double sum = 0.0;
    for (int64_t a = 0; a < n; ++a) sum += std::exp(l[a] - top);
    const double lse = top + std::log(sum);
    for (int64_t a = 0; a < n; ++a) row[a] = l[a] - lse;  // log-probabilities
    int64_t chosen = n - 1;
    if (greedy) {
      chosen = std::max_element(row.begin(), row.end()) - row.begin();
    } else {
      const double u = rng.uniform();
      double cumulative = 0.0;
      for (int64_t a = 0; a < n; ++a) {
        const double p = std::exp(row[a]);
        if (p > 0.0)
          chosen = a;  // rounding may leave u above the total: take the last possible action
        cumulative += p;
        if (u < cumulative) break;
      }
    }
    actions[r] = chosen;
    log_probs[r] = static_cast<float>(row[chosen]);
  }
}

void categorical_sample(const torch::Tensor& logits, Rng& rng, std::span<int64_t> actions,
                        std::span<float> log_probs, bool greedy) {
  const torch::Tensor l = logits.to(torch::kFloat32).contiguous();
  categorical_sample(l.data_ptr<float>(), l.size(0), l.size(1), rng, actions, log_probs, greedy);
}

}  // namespace gammarl::nn
