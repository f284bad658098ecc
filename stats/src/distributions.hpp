#pragma once
// Thin wrappers around Boost.Math so that the policy (errors throw, no silent NaN) is chosen in
// one place. Internal to the library.
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/non_central_t.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace mightysim::stats::detail {

inline double t_cdf(double df, double t) {
  return boost::math::cdf(boost::math::students_t_distribution<double>(df), t);
}
inline double t_sf(double df, double t) {
  return boost::math::cdf(
      boost::math::complement(boost::math::students_t_distribution<double>(df), t));
}
inline double t_ppf(double df, double p) {
  return boost::math::quantile(boost::math::students_t_distribution<double>(df), p);
}
// Upper tail P(T > t) of the noncentral t with df degrees of freedom and noncentrality ncp.
inline double noncentral_t_sf(double df, double ncp, double t) {
  return boost::math::cdf(
      boost::math::complement(boost::math::non_central_t_distribution<double>(df, ncp), t));
}
inline double f_cdf(double d1, double d2, double f) {
  return boost::math::cdf(boost::math::fisher_f_distribution<double>(d1, d2), f);
}
inline double f_sf(double d1, double d2, double f) {
  return boost::math::cdf(
      boost::math::complement(boost::math::fisher_f_distribution<double>(d1, d2), f));
}
inline double f_ppf(double d1, double d2, double p) {
  return boost::math::quantile(boost::math::fisher_f_distribution<double>(d1, d2), p);
}
inline double chi2_sf(double df, double x) {
  return boost::math::cdf(
      boost::math::complement(boost::math::chi_squared_distribution<double>(df), x));
}
inline double norm_cdf(double z) {
  return boost::math::cdf(boost::math::normal_distribution<double>(), z);
}
inline double norm_ppf(double p) {
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}
inline double norm_sf(double z) {
  return boost::math::cdf(boost::math::complement(boost::math::normal_distribution<double>(), z));
}

}  // namespace mightysim::stats::detail
