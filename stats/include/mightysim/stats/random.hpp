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

 private:
  std::array<std::uint64_t, 4> s_;
};

}  // namespace mightysim::stats
