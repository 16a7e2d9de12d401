// The WebAssembly engine's interaction and errors (docs/DESIGN.md, 14): the grab spring pulls
// the grabbed point to the pointer, bad input comes back as the command line's one-line
// message (never a throw across the boundary), and the same line as the native engine's.
//
//   node --no-experimental-fetch tests/studio/engine_behaviour.js BUILD_DIR
'use strict';
const assert = require('assert');
const c = require('./engine_common.js');

// A straight free-flying rod (all three base coordinates free) in zero gravity, grabbed at
// its tip and pulled 5 cm sideways. The spring is then the only external force, so the
// equilibrium is exact: the tip on the target (closed form). The spring is critically damped
// with omega = sqrt(k / m) capped at 1 / (2 dt) = 125 rad/s (engine.cpp), a time constant of
// 8 ms; the slow part is the rod's own bending and swinging about the grabbed point, damped by
// its internal damping and air drag. After 3 s the tip is within kGrabTolerance of the target:
// 1e-3 of the 5 cm pull, far above what the transient leaves (measured 2e-6 of it) and far
// below a pointer's pixel (1 px = 1 mm at 1000 px/m).
const kGrabTolerance = 1e-3;

function freeRodScene() {
  return {
    gravity: [0, 0],
    duration: 3,
    dt: 0.004,
    fps: 60,
    pixels_per_meter: 1000,
    rods: [{
      name: 'free',
      points: [[0.1, 0.3], [0.3, 0.3]],
      model: 'super-clothoid',
      elements: 4,
      material: { EI: 2e-4, rhoS: 0.02, damping: 0.02, air: 0.05 },
      left_end: { position: 'free', angle: 'free' },
    }],
  };
}

function tip(sim, rod) {
  const c = sim.centreline(rod, 4);
  return [c[c.length - 2], c[c.length - 1]];
}

async function main() {
  const build = c.buildDir();
  const M = await c.loadEngine(build);

  // 1. The grab spring's equilibrium (closed form: the tip on the target).
  {
    const sim = new M.Simulation();
    assert.strictEqual(sim.load(JSON.stringify(freeRodScene())), '');
    const start = tip(sim, 0);
    const hit = JSON.parse(sim.pick(start[0] + 0.001, start[1] - 0.002, 0.01));
    assert.strictEqual(hit.rod, 0);
    assert.ok(Math.abs(hit.s - 0.2) <= 1e-9, 'pick: s = ' + hit.s + ' at the tip (L = 0.2 m)');
    assert.ok(Math.abs(hit.distance - Math.hypot(0.001, 0.002)) <= 1e-9, 'pick: distance');
    assert.strictEqual(sim.pick(start[0] + 0.5, start[1], 0.01), '', 'pick: nothing within the radius');
    const target = [start[0], start[1] + 0.05];
    assert.strictEqual(sim.grab(hit.rod, hit.s, target[0], target[1], 1e4), '');
    let previous = Infinity;
    for (let k = 0; k < 180; ++k) {
      assert.strictEqual(sim.advance(1 / 60), '');
      const p = tip(sim, 0);
      const d = Math.hypot(p[0] - target[0], p[1] - target[1]);
      // The first 3 frames (50 ms, six time constants): the tip closes in on the pointer
      // (later the rod's swing about the tip pulls it back and forth around the target).
      if (k < 3) {
        assert.ok(d < previous, 'frame ' + k + ': the grabbed tip moves toward the pointer (' + d + ' m)');
        previous = d;
      }
    }
    const p = tip(sim, 0);
    const d = Math.hypot(p[0] - target[0], p[1] - target[1]);
    assert.ok(d <= kGrabTolerance * 0.05, 'grab: the tip is ' + d + ' m from the target after 3 s');
    console.log('grab: tip ' + d.toExponential(2) + ' m from the target after 3 s (' +
      (d / 0.05).toExponential(2) + ' of the pull)');

    // Dragging: the target moves, the tip follows it.
    sim.drag(target[0] + 0.05, target[1]);
    for (let k = 0; k < 120; ++k) assert.strictEqual(sim.advance(1 / 60), '');
    const q = tip(sim, 0);
    const e = Math.hypot(q[0] - target[0] - 0.05, q[1] - target[1]);
    assert.ok(e <= kGrabTolerance * 0.05, 'drag: the tip is ' + e + ' m from the moved target');
    // Released, the rod coasts: no force pulls it any more (it does not return to the target
    // it was dragged from, and reset puts it back as loaded).
    sim.release();
    assert.strictEqual(sim.advance(0.5), '');
    assert.strictEqual(sim.reset(), '');
    assert.strictEqual(sim.time(), 0);
    assert.deepStrictEqual(tip(sim, 0), start);
    sim.delete();
  }

  // 2. A hanging rod (clamped root, gravity) grabbed at its tip follows a pointer moving up.
  {
    const sim = new M.Simulation();
    assert.strictEqual(sim.load(JSON.stringify(c.rowScene(1, 4))), '');
    const p0 = tip(sim, 0);
    const target = [p0[0] + 0.08, p0[1] + 0.05];
    const hit = JSON.parse(sim.pick(p0[0], p0[1], 1e-6));  // the tip: s = L
    assert.strictEqual(sim.grab(0, hit.s, target[0], target[1], 1e4), '');
    const d0 = Math.hypot(p0[0] - target[0], p0[1] - target[1]);
    for (let k = 0; k < 60; ++k) assert.strictEqual(sim.advance(1 / 60), '');
    const p = tip(sim, 0);
    const d = Math.hypot(p[0] - target[0], p[1] - target[1]);
    assert.ok(d < 0.5 * d0, 'hanging rod: the tip came ' + d + ' m from the pointer (from ' + d0 + ')');
    sim.delete();
  }

  // 3. Errors: one line each, the native engine's line, never a throw.
  const sim = new M.Simulation();
  assert.strictEqual(sim.advance(0.1), 'no scene loaded');
  const bad = [
    ['{"rods": 3}', 'scene: $.rods: expected an array, got 3'],
    ['{"rods": [', null],
    ['{"rodz": []}', null],
    ['{"rods": [{"points": [[0, 0], [1, 0]], "material": {"EI": -1}}]}', null],
  ];
  for (const [text, expected] of bad) {
    const line = sim.load(text);
    assert.ok(line.length > 0 && !line.includes('\n'), 'one line for ' + text + ': ' + JSON.stringify(line));
    const native = c.probe(build, ['run', c.tempFile('bad.json', text), '0', '0.1', '1']);
    assert.strictEqual(line, native.error, 'the native engine says the same');
    if (expected) assert.strictEqual(line, expected);
    console.log('load ' + text + ' -> ' + line);
  }
  assert.strictEqual(sim.load(JSON.stringify(c.rowScene(1, 4))), '');
  assert.match(sim.advance(-1), /^advance: expected seconds in \[0, 3600\], got -1$/);
  assert.match(sim.advance(NaN), /^advance: expected seconds in/);
  assert.match(sim.grab(3, 0, 0, 0, 100), /^grab: no rod 3 \(the scene has 1\)$/);
  assert.match(sim.grab(0, 5, 0, 0, 100), /^grab: s must be in \[0, /);
  assert.match(sim.grab(0, 0, 0, 0, -1), /^grab: stiffness must be in/);
  assert.strictEqual(sim.centreline(7, 4).length, 0);
  sim.delete();
  for (const [points, options] of [['[[0, 0]]', '{}'], ['[[0, 0], [1, 1]]', '{"modle": "arcs"}'],
    ['[[0, 0], [1, "x"]]', '{}'], ['[[0, 0], [1, 1]]', '{"tolerance": -1}'], ['nope', '{}']]) {
    const r = JSON.parse(M.fitStroke(points, options));
    assert.strictEqual(r.ok, false);
    assert.ok(typeof r.error === 'string' && r.error.length > 0 && !r.error.includes('\n'));
    console.log('fitStroke ' + points + ' ' + options + ' -> ' + r.error);
  }
}

main().catch((e) => {
  console.error(e && e.stack ? e.stack : e);
  process.exit(1);
});
