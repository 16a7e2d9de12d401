#pragma once
// Fresnel integrals and the generalized Fresnel integrals of a clothoid element.
//
// Standard (normalized) Fresnel integrals:
//   C(x) = int_0^x cos(pi t^2 / 2) dt,   S(x) = int_0^x sin(pi t^2 / 2) dt.
// Generalized Fresnel integrals (docs/DESIGN.md, The angle-basis curve):
//   X(a, b, c) = int_0^1 cos(a t^2 / 2 + b t + c) dt,
//   Y(a, b, c) = int_0^1 sin(a t^2 / 2 + b t + c) dt.
// A clothoid element of length l, start angle theta, curvature k and curvature slope k'
// ends at r0 + l (X, Y)(k' l^2, k l, theta).

namespace sc::geometry {

struct FresnelPair {
  double c = 0.0;  // C(x), or X(a, b, c) for the generalized integrals
  double s = 0.0;  // S(x), or Y(a, b, c)
};

// C(x), S(x) for every real x; absolute error <= 1e-14 (tests/geometry/fresnel_test.cpp).
// Odd in x: C(-x) = -C(x), S(-x) = -S(x); both tend to 1/2 as x -> +infinity.
FresnelPair fresnel(double x);

// X(a, b, c), Y(a, b, c) for every finite (a, b, c). Pair error |dX| + |dY| <= 1e-13 *
// max(|X| + |Y|, 1 / (1 + |b| + sqrt(|a|))) (docs/DESIGN.md, The angle-basis curve). Uses a
// power series in a built from the moments int_0^1 t^k e^{i(bt+c)} dt when |a| is small (where
// differences of Fresnel integrals lose all digits), and standard Fresnel integrals otherwise.
FresnelPair generalizedFresnel(double a, double b, double c);

}  // namespace sc::geometry
