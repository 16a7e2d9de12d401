// Curves of the curves-file format (docs/FORMATS.md, "Curves file"), for drawing only: the
// engine simulates; the page evaluates a fitted curve to show it and to map it to the world.

// theta(s) on element i at local abscissa u (docs/DESIGN.md 3): clothoid kappa linear between
// the nodal curvatures, arcs kappa constant, polyline joint angles between elements.
function elementTheta(curve, i, theta, u) {
  const l = curve.lengths[i];
  const k = curve.kappa;
  const model = normaliseModel(curve.model);
  if (model === 'clothoid') return theta + k[i] * u + 0.5 * (k[i + 1] - k[i]) * u * u / l;
  if (model === 'arcs') return theta + k[i] * u;
  return theta;
}

export function normaliseModel(model) {
  if (model === 'super-clothoid' || model === 'clothoid') return 'clothoid';
  if (model === 'super-circle' || model === 'arcs') return 'arcs';
  return 'polyline';
}

// Points along the curve, `perElement` intervals per element (Simpson's rule on 8 sub-steps
// per interval: far below a pixel for any drawable curve).
export function sampleCurve(curve, perElement = 16) {
  const model = normaliseModel(curve.model);
  let x = curve.r0[0], y = curve.r0[1], theta = curve.theta0;
  const out = [[x, y]];
  const sub = 8;
  for (let i = 0; i < curve.lengths.length; ++i) {
    if (model === 'polyline' && i > 0) theta += curve.kappa[i - 1];
    const l = curve.lengths[i];
    const h = l / (perElement * sub);
    for (let j = 0; j < perElement; ++j) {
      for (let m = 0; m < sub; ++m) {
        const u0 = (j * sub + m) * h;
        const t0 = elementTheta(curve, i, theta, u0);
        const t1 = elementTheta(curve, i, theta, u0 + 0.5 * h);
        const t2 = elementTheta(curve, i, theta, u0 + h);
        x += h / 6 * (Math.cos(t0) + 4 * Math.cos(t1) + Math.cos(t2));
        y += h / 6 * (Math.sin(t0) + 4 * Math.sin(t1) + Math.sin(t2));
      }
      out.push([x, y]);
    }
    theta = elementTheta(curve, i, theta, l);
  }
  return out;
}

// A curve in sketch pixels (y down) as the same curve in world metres (y up):
// (x, y) -> (x / ppm, (height - y) / ppm) (docs/FORMATS.md, Conventions). The flip reverses
// every angle and curvature; lengths scale by 1 / ppm, curvatures by ppm.
export function curveToWorld(curve, ppm, height) {
  const model = normaliseModel(curve.model);
  return {
    model: curve.model,
    r0: [curve.r0[0] / ppm, (height - curve.r0[1]) / ppm],
    theta0: -curve.theta0,
    lengths: curve.lengths.map((l) => l / ppm),
    kappa: curve.kappa.map((k) => (model === 'polyline' ? -k : -k * ppm)),
  };
}

export function curveLength(curve) {
  return curve.lengths.reduce((a, b) => a + b, 0);
}

// The discrete curvature of a polyline at its interior points (turning angle over the mean
// of the two segments), with the unit normal to the left: for the comb.
export function discreteCurvature(input) {
  // Samples that coincide (an element's end and the next one's start, to rounding) are one.
  let total = 0;
  for (let i = 1; i < input.length; ++i) total += Math.hypot(input[i][0] - input[i - 1][0], input[i][1] - input[i - 1][1]);
  const points = [];
  for (const p of input) {
    const q = points[points.length - 1];
    if (!q || Math.hypot(p[0] - q[0], p[1] - q[1]) > 1e-6 * total) points.push(p);
  }
  const out = [];
  for (let i = 1; i + 1 < points.length; ++i) {
    const [ax, ay] = points[i - 1], [bx, by] = points[i], [cx, cy] = points[i + 1];
    const ux = bx - ax, uy = by - ay, vx = cx - bx, vy = cy - by;
    const lu = Math.hypot(ux, uy), lv = Math.hypot(vx, vy);
    if (lu === 0 || lv === 0) continue;
    const turn = Math.atan2(ux * vy - uy * vx, ux * vx + uy * vy);
    const kappa = turn / (0.5 * (lu + lv));
    const tx = ux / lu + vx / lv, ty = uy / lu + vy / lv;
    const lt = Math.hypot(tx, ty) || 1;
    out.push({ point: points[i], kappa, normal: [-ty / lt, tx / lt] });
  }
  return out;
}

// The point and tangent angle at arc length s along a polyline (for shapes attached to rods).
export function pointAt(points, s) {
  let acc = 0;
  for (let i = 1; i < points.length; ++i) {
    const [ax, ay] = points[i - 1], [bx, by] = points[i];
    const l = Math.hypot(bx - ax, by - ay);
    if (acc + l >= s || i === points.length - 1) {
      const u = l > 0 ? Math.min(1, Math.max(0, (s - acc) / l)) : 0;
      return { x: ax + u * (bx - ax), y: ay + u * (by - ay), angle: Math.atan2(by - ay, bx - ax) };
    }
    acc += l;
  }
  return { x: points[0][0], y: points[0][1], angle: 0 };
}
