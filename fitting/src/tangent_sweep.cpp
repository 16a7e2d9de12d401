#include "tangent_sweep.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

Moments tangentMoments(const ClothoidElement& el, double u) {
  Moments m;
  Vec2 t = el.tangent(0.0);
  integrateTangent<true>(el, 0.0, u, t, m);
  return m;
}

std::vector<Moments> elementMoments(const AngleBasisCurve& curve) {
  std::vector<Moments> full(curve.elementCount());
  if (curve.model() != CurveModel::Polyline)
    for (std::size_t e = 0; e < full.size(); ++e)
      full[e] = tangentMoments(curve.element(e), curve.lengths()[e]);
  return full;
}

}  // namespace sc::fitting::detail
