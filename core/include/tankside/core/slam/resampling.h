#pragma once
// Importance weights in log space and low-variance resampling, for any particle filter.
//
// Weights are kept as logarithms so that a product of many small likelihoods does not
// underflow; normaliseLogWeights() brings them back to a sum of one with log-sum-exp.

#include <vector>

namespace tankside::core {

// Shifts `log_weights` so that their exponentials sum to 1 and returns the log of the old sum.
// NaN counts as -inf (a particle that produced a NaN has lost). When every weight is -inf the
// evidence says nothing about which particle is right: all become uniform and the return
// value is -inf, so a caller can report it.
double normaliseLogWeights(std::vector<double>& log_weights);

// 1 / sum(w^2) of normalised log weights: N for uniform weights, 1 when one particle holds all.
double effectiveSampleSize(const std::vector<double>& log_weights);

// Low-variance (systematic) resampling: one uniform `u` in [0, 1) places N equally spaced
// pointers (u + m) / N on the cumulative weights. Returns, for each new particle, the index of
// the particle it copies, in ascending order. A particle of weight w is copied floor(N w) or
// ceil(N w) times, which keeps the variance lower than N independent draws.
// `log_weights` must be normalised.
std::vector<int> lowVarianceResample(const std::vector<double>& log_weights, double u);

}  // namespace tankside::core
