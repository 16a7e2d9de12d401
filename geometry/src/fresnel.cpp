// Fresnel integrals C, S and the generalized Fresnel integrals X, Y of a clothoid element.
//
// Standard integrals: the power series for |x| < 1.5 and, beyond, the complex continued
// fraction of the auxiliary function (Press et al., Numerical Recipes, 2nd ed., sec. 6.9,
// routine frenel), with the phase pi x^2 / 2 reduced exactly (x^2 mod 4 from an error-free
// square), so the absolute accuracy holds for every real x.
//
// Generalized integrals F(a, b, c) = X + iY = int_0^1 exp(i (a t^2/2 + b t + c)) dt:
//  * small total phase (|b + a/2| <= kMidpointBeta and |a| <= kMidpointSlope, the common case
//    of rod elements): expand about the midpoint t = 1/2, where the odd moments vanish and
//    the double series has only positive-magnitude real coefficients (no cancellation);
//  * |a| <= kSmallSlope: F = e^{ic} sum_n (i a / 2)^n / n! m_{2n}(b), with the moments
//    m_k(b) = int_0^1 t^k e^{ibt} dt by forward recurrence where it is stable (|b| large
//    against k) and otherwise by a power series for the highest moment and downward
//    recurrence. This is the case a difference of Fresnel integrals cannot do.
//  * otherwise: completing the square, F is a difference of Fresnel integrals at
//    z = (a t + b) / sqrt(pi a). The constant (1 + i) / 2 of each large-argument Fresnel value
//    is carried symbolically so that it cancels exactly, and every phase is evaluated from
//    (a, b, c) in double-double arithmetic instead of from pi z^2 / 2.

#include "superclothoid/geometry/fresnel.h"

#include <cmath>
#include <complex>
#include <numbers>

namespace sc::geometry {
namespace {

using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;
constexpr double kSeriesLimit = 1.5;    // below: power series of E(z) = C(z) + i S(z)
constexpr double kSmallSlope = 1e-2;    // |a| at or below: series in a
constexpr double kEps = 1e-17;          // series/continued-fraction stopping test
constexpr double kMidpointBeta = 2.5;   // |b + a/2| at or below, with |a| <= kMidpointSlope:
constexpr double kMidpointSlope = 5.0;  //   the midpoint series

// E(z) = C(z) + i S(z) by its power series, |z| < kSeriesLimit:
// E(z) = sum_k (i pi z^2 / 2)^k / k! * z / (2k + 1).
Complex fresnelSeries(double z) {
  if (z < 0) return -fresnelSeries(-z);
  const double w = 0.5 * kPi * z * z;
  double term = z;  // w^k / k! * z
  double c = z;
  double s = 0.0;
  for (int k = 1; k < 60; ++k) {
    term *= w / k;
    const double contribution = term / (2 * k + 1);
    switch (k & 3) {
      case 0: c += contribution; break;
      case 1: s += contribution; break;
      case 2: c -= contribution; break;
      default: s -= contribution; break;
    }
    if (contribution < kEps * (std::abs(c) + std::abs(s))) break;
  }
  return {c, s};
}

// The auxiliary function B(z), z >= kSeriesLimit, defined by
// E(z) = (1 + i)/2 - exp(i pi z^2 / 2) B(z); B(z) ~ 1 / (i pi z) as z -> infinity.
// Continued fraction of Numerical Recipes' frenel (modified Lentz).
Complex fresnelAuxiliary(double z) {
  constexpr double kTiny = 1e-300;
  const double pix2 = kPi * z * z;
  Complex b(1.0, -pix2);
  Complex cc(1.0 / kTiny, 0.0);
  Complex d = 1.0 / b;
  Complex h = d;
  double n = -1.0;
  for (int k = 2; k < 400; ++k) {
    n += 2.0;
    const double a = -n * (n + 1.0);
    b += 4.0;
    d = 1.0 / (a * d + b);
    cc = b + a / cc;
    const Complex del = cc * d;
    h *= del;
    if (std::abs(del.real() - 1.0) + std::abs(del.imag()) < kEps) break;
  }
  return z * h;
}

// exp(i x) - 1 without cancellation: 2 i sin(x/2) exp(i x/2).
Complex expm1i(double x) {
  const double s = std::sin(0.5 * x);
  const double c = std::cos(0.5 * x);
  return {-2.0 * s * s, 2.0 * s * c};
}

// Double-double helpers for phases.
struct DoubleDouble {
  double hi;
  double lo;
};
DoubleDouble twoSum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  const double err = (a - (s - bb)) + (b - bb);
  return {s, err};
}
Complex expi(const DoubleDouble& phase) {
  const double c = std::cos(phase.hi);
  const double s = std::sin(phase.hi);
  return {c - phase.lo * s, s + phase.lo * c};
}

// Moments m_k(b) = int_0^1 t^k e^{ibt} dt for k = 0..K (K < 32) into m.
void moments(double b, int K, Complex* m) {
  const double ab = std::abs(b);
  // Forward recurrence m_k = (e^{ib} - k m_{k-1}) / (ib) amplifies errors by K! / |b|^K.
  double amplification = 1.0;
  for (int k = 1; k <= K; ++k) amplification *= k / ab;
  const Complex eib(std::cos(b), std::sin(b));
  if (K == 0 || amplification <= 10.0) {
    m[0] = ab < 1e-300 ? Complex(1.0, 0.0) : expm1i(b) / Complex(0.0, b);
    const Complex invIb = ab < 1e-300 ? Complex(0.0) : 1.0 / Complex(0.0, b);
    for (int k = 1; k <= K; ++k) m[k] = (eib - double(k) * m[k - 1]) * invIb;
    return;
  }
  // Highest moment by its power series m_K = sum_j (ib)^j / (j! (K + j + 1)), then the
  // downward recurrence m_{k-1} = (e^{ib} - ib m_k) / k, which damps errors where |b| < k.
  Complex term(1.0, 0.0);
  Complex sum(1.0 / (K + 1), 0.0);
  const Complex ib(0.0, b);
  for (int j = 1; j < 200; ++j) {
    term *= ib / double(j);
    const Complex contribution = term / double(K + j + 1);
    sum += contribution;
    if (std::abs(contribution) < kEps * std::abs(sum)) break;
  }
  m[K] = sum;
  for (int k = K; k >= 1; --k) m[k - 1] = (eib - ib * m[k]) / double(k);
}

// F = e^{i phi(1/2)} int_{-1/2}^{1/2} e^{i (beta u + a u^2 / 2)} du, beta = b + a/2, and
// int_{-1/2}^{1/2} u^{2m} du = 4^{-m} / (2m + 1):
// F e^{-i phi(1/2)} = sum_n (i a / 8)^n / n! sum_p (-1)^p (beta / 2)^{2p} / (2p)! / (2p + 2n + 1).
// 1 / k for k < 128: divisions dominate the series loops otherwise.
struct Reciprocals {
  double value[128];
  constexpr Reciprocals() : value() {
    value[0] = 0.0;
    for (int k = 1; k < 128; ++k) value[k] = 1.0 / k;
  }
};
constexpr Reciprocals kInv;

Complex generalizedMidpoint(double a, double b, double c) {
  const double beta = b + 0.5 * a;
  const double w = 0.25 * beta * beta;  // (beta / 2)^2 <= 1.57
  // (-w)^p / (2p)! for p < kTerms; with w <= 1.57, 12 terms reach 1.57^12 / 24! < 1e-21.
  constexpr int kTerms = 12;
  double wTerms[kTerms];
  wTerms[0] = 1.0;
  int p = 1;
  for (; p < kTerms; ++p) {
    wTerms[p] = -wTerms[p - 1] * w * kInv.value[2 * p - 1] * kInv.value[2 * p];
    if (std::abs(wTerms[p]) < 1e-18) {
      ++p;
      break;
    }
  }
  const int pTerms = p;
  const double alpha = 0.125 * a;  // |alpha| <= 0.625
  double re = 0.0, im = 0.0;
  double slopeTerm = 1.0;  // (a / 8)^n / n!
  for (int n = 0; n < 30; ++n) {
    double inner = 0.0;
    for (int q = 0; q < pTerms; ++q) inner += wTerms[q] * kInv.value[2 * q + 2 * n + 1];
    const double value = slopeTerm * inner;
    switch (n & 3) {
      case 0: re += value; break;
      case 1: im += value; break;
      case 2: re -= value; break;
      default: im -= value; break;
    }
    slopeTerm *= alpha * kInv.value[n + 1];
    if (std::abs(slopeTerm) < 1e-18) break;
  }
  const double phase = 0.125 * a + 0.5 * b + c;  // phi(1/2)
  const double cp = std::cos(phase), sp = std::sin(phase);
  return {cp * re - sp * im, sp * re + cp * im};
}

Complex generalizedSmallSlope(double a, double b, double c) {
  // Number of terms: (|a|/2)^n / n! below 1e-18 (at most 8 for |a| <= 1e-2).
  int terms = 1;
  double weight = 1.0;
  while (terms < 15) {
    weight *= 0.5 * std::abs(a) / terms;
    if (weight < 1e-18) break;
    ++terms;
  }
  Complex m[32];
  moments(b, 2 * (terms - 1), m);
  Complex sum = 0.0;
  Complex factor(1.0, 0.0);
  const Complex step(0.0, 0.5 * a);
  for (int n = 0; n < terms; ++n) {
    sum += factor * m[2 * n];
    factor *= step / double(n + 1);
  }
  return Complex(std::cos(c), std::sin(c)) * sum;
}

// a > kSmallSlope: completing the square (see the file comment).
Complex generalizedLargeSlope(double a, double b, double c) {
  const double scale = std::sqrt(kPi * a);
  const double z0 = b / scale;
  const double z1 = (a + b) / scale;

  // Phase at the stationary point t* = -b/a: c - b^2 / (2a), in double-double.
  const double p = b * b;
  const double pe = std::fma(b, b, -p);
  const double d = 2.0 * a;
  const double q = p / d;
  const double qe = (std::fma(-q, d, p) + pe) / d;
  DoubleDouble stationary = twoSum(c, -q);
  stationary.lo -= qe;

  Complex bracket = 0.0;  // multiplies e^{i phi*}
  Complex rest = 0.0;     // already carries its own phase
  auto endpoint = [&](double z, double sign, const DoubleDouble& phase) {
    // Adds sign * E(z) * e^{i phi*} with E(z) expressed without large phases.
    if (std::abs(z) < kSeriesLimit) {
      bracket += sign * fresnelSeries(z);
    } else {
      const double sz = z > 0 ? 1.0 : -1.0;
      bracket += sign * sz * Complex(0.5, 0.5);
      rest -= sign * sz * expi(phase) * fresnelAuxiliary(std::abs(z));
    }
  };
  DoubleDouble phase1 = twoSum(b, c);
  const DoubleDouble phase1b = twoSum(0.5 * a, phase1.hi);
  phase1 = {phase1b.hi, phase1b.lo + phase1.lo};
  endpoint(z1, +1.0, phase1);
  endpoint(z0, -1.0, DoubleDouble{c, 0.0});
  return std::sqrt(kPi / a) * (expi(stationary) * bracket + rest);
}

}  // namespace

FresnelPair fresnel(double x) {
  const double ax = std::abs(x);
  Complex e;
  if (ax < kSeriesLimit) {
    e = fresnelSeries(ax);
  } else if (ax > 1e150) {
    e = Complex(0.5, 0.5);  // |B| < 1e-150
  } else {
    // pi x^2 / 2 mod 2 pi = (pi / 2) (x^2 mod 4), with x^2 split exactly into p + pe.
    const double p = ax * ax;
    const double pe = std::fma(ax, ax, -p);
    const double r = std::fmod(p, 4.0) + std::fmod(pe, 4.0);
    const double phase = 0.5 * kPi * r;
    e = Complex(0.5, 0.5) - Complex(std::cos(phase), std::sin(phase)) * fresnelAuxiliary(ax);
  }
  if (x < 0) e = -e;
  return {e.real(), e.imag()};
}

FresnelPair generalizedFresnel(double a, double b, double c) {
  // F(-a, -b, -c) = conj F(a, b, c): reduce to a >= 0.
  const bool negate = a < 0;
  if (negate) {
    a = -a;
    b = -b;
    c = -c;
  }
  Complex f;
  if (a <= kMidpointSlope && std::abs(b + 0.5 * a) <= kMidpointBeta) {
    f = generalizedMidpoint(a, b, c);
  } else if (a <= kSmallSlope) {
    f = generalizedSmallSlope(a, b, c);
  } else {
    f = generalizedLargeSlope(a, b, c);
  }
  return {f.real(), negate ? -f.imag() : f.imag()};
}

}  // namespace sc::geometry
