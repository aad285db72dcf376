#pragma once
// Per-sample moments of the advantages under the two discounts the adaptive rule compares,
// so that the rule can ask whether their difference stands out of the batch's noise
// (discount.min_z). Plain sums: a learner adds samples (or merges intervals) and the rule
// reads means, variances and the standard error of any weighted difference.
#include <cmath>
#include <cstdint>
#include <span>

namespace gammarl::discount {

struct AdvantageMoments {
  double n = 0, sum_lo = 0, sum_hi = 0, sq_lo = 0, sq_hi = 0, cross = 0;

  void add(double lo, double hi) {
    n += 1;
    sum_lo += lo;
    sum_hi += hi;
    sq_lo += lo * lo;
    sq_hi += hi * hi;
    cross += lo * hi;
  }
  void add(std::span<const float> lo, std::span<const float> hi) {
    for (size_t i = 0; i < lo.size(); ++i) add(lo[i], hi[i]);
  }
  void merge(const AdvantageMoments& o) {
    n += o.n;
    sum_lo += o.sum_lo;
    sum_hi += o.sum_hi;
    sq_lo += o.sq_lo;
    sq_hi += o.sq_hi;
    cross += o.cross;
  }
  double mean_lo() const { return n > 0 ? sum_lo / n : 0.0; }
  double mean_hi() const { return n > 0 ? sum_hi / n : 0.0; }
  // Standard error of mean(w_lo A_lo - w_hi A_hi) over the samples, treating them as
  // independent (they are not quite: samples of one trajectory are correlated, so this is
  // a lower bound and min_z a loose gate; docs/discount.md). 0 with fewer than 2 samples.
  double se_of_difference(double w_lo = 1.0, double w_hi = 1.0) const {
    if (n < 2) return 0.0;
    const double m_lo = mean_lo(), m_hi = mean_hi();
    const double var_lo = (sq_lo - n * m_lo * m_lo) / (n - 1);
    const double var_hi = (sq_hi - n * m_hi * m_hi) / (n - 1);
    const double cov = (cross - n * m_lo * m_hi) / (n - 1);
    const double var = w_lo * w_lo * var_lo + w_hi * w_hi * var_hi - 2 * w_lo * w_hi * cov;
    return var > 0 ? std::sqrt(var / n) : 0.0;
  }
};

}  // namespace gammarl::discount
