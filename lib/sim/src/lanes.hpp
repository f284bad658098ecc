#pragma once
// Lane math of the lockstep kernel (private to lib/sim): the SIMD lane type and the vectorised
// sin, cos and logistic function (the listing profile's libm math is listing_math.hpp).
// Header-only, so the kernel's one translation unit inlines it.
#include <Eigen/Core>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <vector>

namespace mightysim::detail {

constexpr int kLanes = 8;
using Lane = Eigen::Array<double, kLanes, 1>;

// Copies slot `from`'s lane of every one of a block's `per_block` Lanes in v (blocks of kLanes
// slots, stored block after block) to slot `to`: a finished slot takes the last active one.
inline void move_lane(std::vector<Lane>& v, int per_block, int from, int to) {
  const std::size_t bf = static_cast<std::size_t>(from / kLanes) * per_block;
  const std::size_t bt = static_cast<std::size_t>(to / kLanes) * per_block;
  for (int j = 0; j < per_block; ++j) v[bt + j][to % kLanes] = v[bf + j][from % kLanes];
}

constexpr double kTwoPi = 2 * std::numbers::pi;

// The lane type of the kernel's element-wise code, a GCC/Clang vector: every operation is one
// SIMD instruction on all lanes (one AVX-512 register, or two AVX or four SSE ones), a
// comparison gives a lane mask (all bits set where it holds) and `mask ? a : b` picks lane by
// lane, without branches. These are the IEEE operations of scalar code applied lane by lane,
// so they give the same bits. Lanes are stored as `Lane` and loaded into registers as `Vec`.
using Vec = double __attribute__((vector_size(kLanes * sizeof(double))));
using Mask = std::int64_t __attribute__((vector_size(kLanes * sizeof(double))));

inline Vec vec(const Lane& lane) {
  Vec v;
  std::memcpy(&v, lane.data(), sizeof v);
  return v;
}
inline void store(Lane& lane, const Vec& v) {
  std::memcpy(lane.data(), &v, sizeof v);
}
inline Vec splat(double value) {
  Vec v;
  for (int k = 0; k < kLanes; ++k) v[k] = value;
  return v;
}
// Whether a mask holds in some lane.
inline bool any(const Mask& m) {
  std::int64_t all = 0;
  for (int k = 0; k < kLanes; ++k) all |= m[k];
  return all != 0;
}
// The lanes whose bits are equal (+0 and -0 differ): a repeat must be exact.
inline Mask same_bits(const Vec& a, const Vec& b) {
  return std::bit_cast<Mask>(a) == std::bit_cast<Mask>(b);
}

// sin and cos of x in [0, 2*pi), vectorised: Cody-Waite reduction to r in [-pi/4, pi/4] by the
// nearest multiple of pi/2, then the Cephes minimax polynomials (about 1 ulp). Eigen 3.4 has
// no double-precision vector sin/cos, and libm's scalar sincos would dominate the step.
inline void sincos_vector(const Lane& x, Lane& sin_out, Lane& cos_out) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPiOver2Hi = 1.57079632679489655800e+00;  // pi/2 rounded to double
  constexpr double kPiOver2Lo = 6.12323399573676603587e-17;  // pi/2 - kPiOver2Hi
  const Lane q = (x * kTwoOverPi + 0.5).floor();
  const Lane r = (x - q * kPiOver2Hi) - q * kPiOver2Lo;
  const Lane z = r * r;
  const Lane sin_r = r + r * z *
                             (((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z +
                                 2.75573136213857245213e-6) *
                                    z -
                                1.98412698295895385996e-4) *
                                   z +
                               8.33333333332211858878e-3) *
                                  z -
                              1.66666666666666307295e-1);
  const Lane cos_r = 1.0 - 0.5 * z +
                     z * z *
                         (((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z -
                             2.75573141792967388112e-7) *
                                z +
                            2.48015872888517045348e-5) *
                               z -
                           1.38888888888730564116e-3) *
                              z +
                          4.16666666666665929218e-2);
  const Lane quadrant = q - 4.0 * (q * 0.25).floor();  // q mod 4, in {0, 1, 2, 3}
  // Plain lane loops: GCC turns these ternaries into masked SIMD, Eigen's select would not.
  for (int k = 0; k < kLanes; ++k) {
    const double qk = quadrant[k];
    const bool swap = qk == 1.0 || qk == 3.0;
    const double sk = swap ? cos_r[k] : sin_r[k];
    const double ck = swap ? sin_r[k] : cos_r[k];
    sin_out[k] = qk >= 2.0 ? -sk : sk;
    cos_out[k] = (qk == 1.0 || qk == 2.0) ? -ck : ck;
  }
}

// a * b + c with one rounding, on every build (docs/architecture.md, "The FMA rule"): std::fma
// is exactly specified, so the result is the same on every CPU. With FMA hardware (the default
// -march=native here) it is one vfmadd instruction; a build without it (x86-64-v2, the
// `portable` preset) calls the C library's fma, slower but bit-identical.
inline double mul_add(double a, double b, double c) {
  return std::fma(a, b, c);
}
inline Vec mul_add(const Vec& a, const Vec& b, const Vec& c) {
  Vec r;
  for (int k = 0; k < kLanes; ++k) r[k] = std::fma(a[k], b[k], c[k]);
  return r;
}

// The logistic function 1 / (1 + exp(-x)) of `count` values without libm: exp(t) = 2^n exp(r)
// with n = round(t / ln 2) and |r| <= ln(2)/2, where exp(r) is its Taylor polynomial of degree
// 13 (truncation error below 1e-17 relative). t is clamped to [-700, 700] so that 2^n stays a
// normal double; beyond that the logistic is 0 or 1 to within 1e-304 anyway. Eigen 3.4's own
// vector exp spends a division per call, which made it the kernel's bottleneck. The values are
// independent, so a call over all hidden units of a block runs at SIMD throughput.
inline void sigmoid_vector(const double* in, double* result, int count) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2, upper bits (exact times n)
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
  // Adding 1.5 * 2^52 rounds to the nearest integer and leaves n in the low mantissa bits;
  // this vectorises where std::floor and std::bit_cast do not (GCC 12).
  constexpr double kRoundMagic = 6755399441055744.0;
  for (int k = 0; k < count; ++k) {
    const double neg = -in[k];
    const double t = neg < -700.0 ? -700.0 : (neg > 700.0 ? 700.0 : neg);
    const double shifted = mul_add(t, kLog2e, kRoundMagic);
    const double n = shifted - kRoundMagic;
    const double r = mul_add(-n, kLn2Lo, mul_add(-n, kLn2Hi, t));
    double p = 1.0 / 6227020800.0;  // 1/13!
    p = mul_add(p, r, 1.0 / 479001600.0);
    p = mul_add(p, r, 1.0 / 39916800.0);
    p = mul_add(p, r, 1.0 / 3628800.0);
    p = mul_add(p, r, 1.0 / 362880.0);
    p = mul_add(p, r, 1.0 / 40320.0);
    p = mul_add(p, r, 1.0 / 5040.0);
    p = mul_add(p, r, 1.0 / 720.0);
    p = mul_add(p, r, 1.0 / 120.0);
    p = mul_add(p, r, 1.0 / 24.0);
    p = mul_add(p, r, 1.0 / 6.0);
    p = mul_add(p, r, 0.5);
    p = mul_add(p, r, 1.0);
    p = mul_add(p, r, 1.0);
    // 2^n: the exponent field (n + 1023) << 52, taken from the low bits of `shifted`.
    std::uint64_t bits;
    std::memcpy(&bits, &shifted, sizeof bits);
    bits = (bits + 1023) << 52;
    double scale;
    std::memcpy(&scale, &bits, sizeof scale);
    result[k] = 1.0 / (1.0 + p * scale);
  }
}

}  // namespace mightysim::detail
