// The two distribution functions the residual tests and the confidence intervals need: the
// standard normal quantile and the chi-square upper tail probability.
#ifndef ADAPTUNE_IDENTIFY_DISTRIBUTIONS_H_
#define ADAPTUNE_IDENTIFY_DISTRIBUTIONS_H_

namespace adaptune {

// z with P(Z <= z) = p for a standard normal Z, p in (0, 1) (e.g. 0.975 -> 1.959964); Acklam's
// rational approximation refined by one Halley step on erfc, so about 1e-15 relative. Throws
// std::invalid_argument for p outside (0, 1).
double NormalQuantile(double p);

// P(X > x) for X chi-square with `dof` > 0 degrees of freedom (x >= 0): the regularised upper
// incomplete gamma Q(dof / 2, x / 2), by its series below a + 1 and its continued fraction above
// (Numerical Recipes' gammq), to about 1e-14. x <= 0 gives 1. Throws std::invalid_argument for
// dof <= 0.
double ChiSquareSurvival(double x, double dof);

}  // namespace adaptune

#endif  // ADAPTUNE_IDENTIFY_DISTRIBUTIONS_H_
