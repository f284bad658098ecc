#include "mightysim/stats/series.hpp"

#include "mightysim/stats/descriptive.hpp"

namespace mightysim::stats {

SeriesResult analyze_series(std::span<const double> x) {
  validate_sample(x, "series");
  SeriesResult r;
  r.n = x.size();
  r.mean = mean(x);
  double num = 0.0;
  double den = 0.0;
  for (std::size_t t = 0; t < x.size(); ++t) {
    const double d = x[t] - r.mean;
    den += d * d;
    if (t + 1 < x.size()) num += d * (x[t + 1] - r.mean);
  }
  if (den == 0.0) {
    r.notes.push_back("series: all values are equal, the autocorrelation is undefined");
    return r;
  }
  const double r1 = num / den;
  r.lag1_autocorrelation = r1;
  if (r1 <= -1.0) {
    r.notes.push_back("series: lag-1 autocorrelation -1, the effective sample size is undefined");
    return r;
  }
  r.effective_sample_size = static_cast<double>(r.n) * (1.0 - r1) / (1.0 + r1);
  if (r1 < 0.0) {
    r.notes.push_back(
        "series: negative lag-1 autocorrelation, the AR(1) effective sample size exceeds n");
  }
  return r;
}

}  // namespace mightysim::stats
