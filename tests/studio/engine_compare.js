// The WebAssembly engine against the native one (docs/DESIGN.md, 14): the same stroke fitted
// in both gives the same curve, the same scene run for 1 s in both gives the same
// centrelines. The native side is the probe (studio/engine/engine_probe.cpp), built from the
// same engine.cpp against the native libraries.
//
//   node --no-experimental-fetch tests/studio/engine_compare.js BUILD_DIR
'use strict';
const assert = require('assert');
const c = require('./engine_common.js');

// Fitting: the curves agree to 1e-9 relative. Both builds run the same code in IEEE double
// without FMA contraction (wasm has no fused multiply-add; the native build is x86-64 without
// -march, no -ffast-math in either); what differs is the maths library (musl's sin/cos/atan2
// in emscripten, glibc's natively), within an ulp or two per call, which Levenberg-
// Marquardt's converged solution damps rather than amplifies.
const kFitRelative = 1e-9;
// Simulation: the centrelines after 1 s agree to 1e-6 of the rod length (the bound).
// The same per-call differences as above enter every step; the adaptive step control is the
// one place a difference could grow (a step accepted on one side and halved on the other),
// so the step counts must agree too.
const kRunRelative = 1e-6;

function compareCurves(wasm, native, label) {
  assert.strictEqual(wasm.model, native.model, label + ': model');
  assert.strictEqual(wasm.lengths.length, native.lengths.length, label + ': segment count');
  const L = native.lengths.reduce((a, b) => a + b, 0);
  const kMax = Math.max(1 / L, ...native.kappa.map(Math.abs));
  let worst = 0;
  const rel = (a, b, scale) => {
    const r = Math.abs(a - b) / scale;
    worst = Math.max(worst, r);
    return r;
  };
  for (let a = 0; a < 2; ++a) rel(wasm.r0[a], native.r0[a], L);
  rel(wasm.theta0, native.theta0, 1);
  native.lengths.forEach((l, i) => rel(wasm.lengths[i], l, L));
  native.kappa.forEach((k, i) => rel(wasm.kappa[i], k, kMax));
  assert.ok(worst <= kFitRelative, label + ': curves differ by ' + worst + ' (relative) > ' + kFitRelative);
  return worst;
}

// Two JSON values equal in structure, strings and booleans, numbers within `relative` of
// `scale(path)`; returns the worst relative difference.
function compareJson(a, b, where, scale, relative) {
  if (typeof b === 'number') {
    assert.strictEqual(typeof a, 'number', where);
    const r = Math.abs(a - b) / scale;
    assert.ok(r <= relative, where + ': ' + a + ' vs ' + b);
    return r;
  }
  if (Array.isArray(b)) {
    assert.ok(Array.isArray(a) && a.length === b.length, where + ': array length');
    return Math.max(0, ...b.map((v, i) => compareJson(a[i], v, where + '[' + i + ']', scale, relative)));
  }
  if (b !== null && typeof b === 'object') {
    assert.deepStrictEqual(Object.keys(a).sort(), Object.keys(b).sort(), where + ': keys');
    return Math.max(0, ...Object.keys(b).map((k) => compareJson(a[k], b[k], where + '.' + k, scale, relative)));
  }
  assert.strictEqual(a, b, where);
  return 0;
}

async function main() {
  const build = c.buildDir();
  const M = await c.loadEngine(build);
  assert.strictEqual(M.version(), '0.1.0 (wasm)');

  // 1. The same strokes fitted in both, the three models.
  const strokes = { wavy100: c.wavyStroke(100), wavy30: c.wavyStroke(30) };
  for (const [name, points] of Object.entries(strokes))
    for (const model of ['clothoid', 'arcs', 'polyline']) {
      const options = JSON.stringify({ model, tolerance: 1 });
      const wasm = JSON.parse(M.fitStroke(JSON.stringify(points), options));
      const native = c.probe(build, ['fit', c.tempFile('points.json', JSON.stringify(points)),
        c.tempFile('options.json', options)]);
      assert.ok(wasm.ok && native.ok, name + ' ' + model + ': ' + (wasm.error || native.error));
      assert.strictEqual(wasm.pieces.length, native.pieces.length, name + ' ' + model + ': pieces');
      let worst = 0;
      wasm.pieces.forEach((piece, i) => {
        worst = Math.max(worst, compareCurves(piece, native.pieces[i], name + ' ' + model));
      });
      assert.ok(Math.abs(wasm.rmsPx - native.rmsPx) <= kFitRelative * Math.max(1, native.rmsPx));
      console.log('fit ' + name + ' ' + model + ': ' + wasm.segments + ' segments, worst relative difference ' +
        worst.toExponential(2));
    }

  // 2. The scene `animate` assembles from a sketch (assembleScene in both): the same scene
  // file, every number within 1e-9 of the drawing's size in metres (its fitted curves, mapped
  // to the world) -- or of 1 for dimensionless and small values.
  {
    const sketch = JSON.stringify({
      width: 500, height: 400,
      strokes: [
        { name: 'stem', points: c.wavyStroke(60).map(([x, y]) => [250 + (y - 200) * 0.3, 390 - x * 0.8]) },
        { name: 'leaf', points: c.wavyStroke(40).map(([x, y]) => [250 + x * 0.3, 200 + (y - 200) * 0.5]) },
      ],
    });
    const options = JSON.stringify({ tolerance: 1 });
    const wasm = JSON.parse(M.sceneFromSketch(sketch, options));
    const native = c.probe(build, ['scene', c.tempFile('sketch.json', sketch), c.tempFile('options.json', options)]);
    assert.ok(wasm.ok && native.ok, 'sceneFromSketch: ' + (wasm.error || native.error));
    assert.ok(wasm.scene.rods.length >= 2, 'two strokes, ' + wasm.scene.rods.length + ' rods');
    const worst = compareJson(wasm.scene, native.scene, 'scene', 1, kFitRelative);
    assert.deepStrictEqual(wasm.notes, native.notes);
    const bad = JSON.parse(M.sceneFromSketch('{"strokes": 3}', '{}'));
    assert.deepStrictEqual(bad, { ok: false, error: 'sketch: $.strokes: expected an array, got 3' });
    console.log('sceneFromSketch: ' + wasm.scene.rods.length + ' rods, worst difference ' + worst.toExponential(2) +
      '; ' + wasm.notes.length + ' notes as natively');
    // The assembled scene runs (what the studio does next).
    const sim = new M.Simulation();
    assert.strictEqual(sim.load(JSON.stringify(wasm.scene)), '');
    assert.strictEqual(sim.advance(0.1), '');
    sim.delete();
  }

  // 3. The same scene, 1 s, advanced frame by frame (1/30 s) in both.
  for (const integrator of ['implicit-midpoint', 'semi-implicit']) {
    const scene = JSON.stringify(c.rowScene(4, 4, integrator));
    const sceneFile = c.tempFile('scene.json', scene);
    const native = c.probe(build, ['run', sceneFile, '1', String(1 / 30), '4']);
    assert.strictEqual(native.error, '', native.error);
    const sim = new M.Simulation();
    assert.strictEqual(sim.load(scene), '');
    while (sim.time() < 1 - 1e-12) {
      const error = sim.advance(Math.min(1 / 30, 1 - sim.time()));
      assert.strictEqual(error, '', error);
    }
    assert.strictEqual(sim.time(), native.time, integrator + ': time');
    assert.strictEqual(sim.steps(), native.steps, integrator + ': accepted steps');
    let worst = 0;
    for (let i = 0; i < sim.rodCount(); ++i) {
      const w = sim.centreline(i, 4);
      const n = native.centrelines[i];
      assert.strictEqual(w.length, n.length);
      let L = 0;
      for (let k = 2; k < n.length; k += 2) L += Math.hypot(n[k] - n[k - 2], n[k + 1] - n[k - 1]);
      for (let k = 0; k < n.length; ++k) worst = Math.max(worst, Math.abs(w[k] - n[k]) / L);
    }
    sim.delete();
    assert.ok(worst <= kRunRelative, integrator + ': centrelines differ by ' + worst + ' L > ' + kRunRelative);
    console.log('run ' + integrator + ' 1 s: ' + native.steps + ' steps in both, worst difference ' +
      worst.toExponential(2) + ' L');
  }
}

main().catch((e) => {
  console.error(e && e.stack ? e.stack : e);
  process.exit(1);
});
