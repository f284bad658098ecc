#pragma once
#include <array>
#include <cstdint>

// A small, fully specified random engine, so that a seeded bootstrap gives the same numbers on
// every platform and standard library (std distributions are implementation-defined).
namespace mightysim::stats {

// SplitMix64 (Steele, Lea, Flood 2014; Vigna's reference code), used to expand a seed.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();

 private:
  std::uint64_t state_;
};

// xoshiro256** 1.0 (Blackman and Vigna), state seeded with four SplitMix64(seed) outputs.
class Xoshiro256StarStar {
 public:
  explicit Xoshiro256StarStar(std::uint64_t seed);
  std::uint64_t next();
  // Uniform integer in [0, n), n >= 1, by Lemire's multiply-and-reject method: with x the
  // next 64-bit output, m = x * n as a 128-bit product and l its low 64 bits, accept
  // floor(m / 2^64) unless l < (2^64 - n) mod n, in which case draw again. Unbiased.
  std::uint64_t uniform_index(std::uint64_t n);
  // Uniform double in the open interval (0, 1): (k + 0.5) / 2^53 with k the top 53 bits of the
  // next output, so 0 and 1 never occur and the inverse of a normal cdf stays finite.
  double uniform_open01();

 private:
  std::array<std::uint64_t, 4> s_;
};

// A standard normal draw by inversion, Phi^-1(u) with u = rng.uniform_open01() and Boost.Math's
// normal quantile: one engine output per draw, the same numbers on every platform.
double standard_normal(Xoshiro256StarStar& rng);

}  // namespace mightysim::stats
