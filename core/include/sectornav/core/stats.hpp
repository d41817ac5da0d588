#pragma once
/// \file
/// Quantiles of the normal and chi-square distributions, for gates and
/// residual tests at any probability, and the one sample quantile that every
/// table of the project (batch, report, eval-localize, tests) uses.

#include <vector>

namespace sectornav {

/// The q-quantile (0 <= q <= 1) of a sample by linear interpolation between
/// order statistics (Hyndman and Fan's definition 7, the default of R and
/// NumPy): with the values sorted, position q (n - 1), interpolated. The
/// median of an even-sized sample is the mean of the middle two. NaN for an
/// empty sample; q outside [0, 1] is clamped.
double sample_quantile(std::vector<double> values, double q);

/// sample_quantile(values, 0.5).
double median(std::vector<double> values);

/// The p-quantile of the standard normal distribution, 0 < p < 1 (Acklam's
/// rational approximation refined by one Halley step: relative error below
/// 1e-12).
double normal_quantile(double p);

/// The p-quantile of the chi-square distribution with `dof` degrees of
/// freedom, 0 < p < 1: closed forms for 1 and 2 degrees of freedom (the
/// square of a normal quantile; -2 ln(1-p)), above them the root of the
/// regularized incomplete gamma function (Newton's method from the
/// Wilson-Hilferty approximation). 0 for dof <= 0.
double chi2_quantile(int dof, double p);

}  // namespace sectornav
