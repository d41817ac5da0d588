#pragma once
/// \file
/// Quantiles of the normal and chi-square distributions, for gates and
/// residual tests at any probability.

namespace sectornav {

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
