#pragma once
/// \file
/// The one seeded random number generator of a run (STYLE.md, practice 4).
/// Its output is defined here bit for bit (xoshiro256** seeded by splitmix64,
/// Box-Muller normals), so runs repeat across standard libraries, unlike the
/// distributions of <random>, whose algorithms are implementation-defined.

#include <cstdint>

namespace sectornav {

class Rng {
 public:
  /// A generator whose whole sequence is fixed by `seed`.
  explicit Rng(std::uint64_t seed);

  /// An independent generator for one consumer (the sonar, the slip model,
  /// ...): drawing from one stream never shifts another's numbers.
  Rng stream(std::uint64_t stream_id) const;

  /// 64 uniformly distributed bits.
  std::uint64_t next();
  /// Uniform on [0, 1), 53 bits of resolution.
  double uniform();
  /// Standard normal N(0, 1).
  double normal();
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }

  std::uint64_t seed() const { return seed_; }

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
};

}  // namespace sectornav
