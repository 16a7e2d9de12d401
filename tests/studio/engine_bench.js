// The studio engine's numbers (docs/PERFORMANCE.md, "The studio engine"; docs/DESIGN.md, 14):
// steps per second of the WebAssembly engine against the native one on the same scene (20
// rods of N = 4), the time to fit one stroke of 100 points, the size of the build, and with
// --build the time of a clean WebAssembly build. Prints a table.
//
//   node --no-experimental-fetch tests/studio/engine_bench.js BUILD_DIR [--build]
//
// Not a test: no bound is asserted (the machine is shared); the targets are in the table.
// Rates are per CPU second of the process (node's process.cpuUsage, the probe's std::clock):
// on a shared machine wall time measures the other users' load. Node's CPU time includes its
// background threads (the optimizing compiler, the collector), the WebAssembly side's honest
// cost; the wall-clock real-time factor is shown beside it.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { execFileSync } = require('child_process');
const c = require('./engine_common.js');

const kRuns = 3;         // timed runs per row (after one warm-up run); the best is reported
const kSeconds = 2;      // simulated seconds per run
const kFitRepeats = 20;  // fits per timed fit run

function cpuSeconds() {
  const u = process.cpuUsage();
  return (u.user + u.system) / 1e6;
}

function best(values) {
  return Math.max(...values);
}

async function main() {
  const build = c.buildDir();
  const M = await c.loadEngine(build);
  const rows = [];

  // Stepping: the same scene, advanced frame by frame (1/30 s) in the browser's way.
  for (const integrator of ['implicit-midpoint', 'semi-implicit']) {
    const scene = JSON.stringify(c.rowScene(20, 4, integrator));
    const file = c.tempFile('scene.json', scene);
    const wasm = [];
    const wasmWall = [];
    let steps = 0;
    let cold = 0;
    for (let r = 0; r <= kRuns; ++r) {
      const sim = new M.Simulation();
      sim.load(scene);
      const t0 = performance.now();
      const cpu0 = cpuSeconds();
      for (let k = 0; k < 30 * kSeconds; ++k) {
        const e = sim.advance(1 / 30);
        if (e) throw new Error(e);
      }
      const cpu = cpuSeconds() - cpu0;
      const s = (performance.now() - t0) / 1000;
      steps = sim.steps();
      if (r === 0) cold = steps / cpu;  // the first run compiles (the engine's tiers warm up)
      else {
        wasm.push(steps / cpu);
        wasmWall.push(steps / s);
      }
      sim.delete();
    }
    const native = [];
    const nativeWall = [];
    for (let r = 0; r < kRuns; ++r) {
      const b = c.probe(build, ['bench', file, String(kSeconds)]);
      native.push(b.stepsPerCpuSecond);
      nativeWall.push(b.stepsPerSecond);
    }
    const w = best(wasm), n = best(native);
    rows.push(['steps per CPU s, 20 rods N = 4, ' + integrator + ' (' + steps + ' steps / ' + kSeconds + ' s)',
      w.toFixed(0) + ' (first run ' + cold.toFixed(0) + ')', n.toFixed(0), (n / w).toFixed(2) + 'x',
      'within 2x']);
    rows.push(['  real-time factor, CPU (wall, best run)',
      (w * kSeconds / steps).toFixed(2) + ' (' + (best(wasmWall) * kSeconds / steps).toFixed(2) + ')',
      (n * kSeconds / steps).toFixed(2) + ' (' + (best(nativeWall) * kSeconds / steps).toFixed(2) + ')', '',
      '>= 1']);
  }

  // Fitting one stroke of 100 points (clothoid, 1 px), as on pointer-up.
  {
    const points = JSON.stringify(c.wavyStroke(100));
    const file = c.tempFile('points.json', points);
    for (let k = 0; k < 50; ++k) M.fitStroke(points, '{}');  // warm-up (the tiers)
    const wasm = [];
    for (let r = 0; r < kRuns; ++r) {
      const cpu0 = cpuSeconds();
      for (let k = 0; k < kFitRepeats; ++k) M.fitStroke(points, '{}');
      wasm.push(kFitRepeats / (1000 * (cpuSeconds() - cpu0)));
    }
    const first = JSON.parse(M.fitStroke(points, '{}'));
    const native = [];
    for (let r = 0; r < kRuns; ++r)
      native.push(1 / c.probe(build, ['fitbench', file, String(kFitRepeats)]).cpuMsPerFit);
    const w = 1 / best(wasm), n = 1 / best(native);
    rows.push(['fit one stroke, 100 points, clothoid 1 px (' + first.segments + ' segments), CPU ms',
      w.toFixed(2), n.toFixed(2), (w / n).toFixed(2) + 'x', '< 5 ms']);
  }

  const dir = path.join(build, 'studio', 'engine');
  const size = (f) => fs.statSync(path.join(dir, f)).size;
  rows.push(['engine.wasm, KiB', (size('engine.wasm') / 1024).toFixed(0), '', '', '']);
  rows.push(['engine.js, KiB', (size('engine.js') / 1024).toFixed(0), '', '', '']);

  if (process.argv.includes('--build')) {
    // A clean WebAssembly build in a temporary tree, as scripts/build makes it (2 jobs).
    const root = path.resolve(__dirname, '..', '..');
    const tree = fs.mkdtempSync(path.join(os.tmpdir(), 'sc-wasm-build-'));
    const env = { ...process.env, NODE_PATH: process.env.NODE_PATH || '/usr/share/nodejs' };
    const t0 = performance.now();
    execFileSync('emcmake', ['cmake', '-S', path.join(root, 'studio', 'engine'), '-B', tree, '-G', 'Ninja',
      '-DCMAKE_BUILD_TYPE=Release'], { env, stdio: 'ignore' });
    execFileSync('cmake', ['--build', tree, '--parallel', '2'], { env, stdio: 'ignore' });
    rows.push(['clean WebAssembly build (2 jobs), s', ((performance.now() - t0) / 1000).toFixed(0), '', '',
      '< ~180 s']);
    fs.rmSync(tree, { recursive: true, force: true });
  }

  const header = ['', 'wasm (node ' + process.version + ')', 'native', 'ratio', 'target'];
  const widths = header.map((h, i) => Math.max(h.length, ...rows.map((r) => String(r[i]).length)));
  const line = (r) => '| ' + r.map((v, i) => String(v).padEnd(widths[i])).join(' | ') + ' |';
  console.log(line(header));
  console.log('|' + widths.map((w) => '-'.repeat(w + 2)).join('|') + '|');
  for (const r of rows) console.log(line(r));
}

main().catch((e) => {
  console.error(e && e.stack ? e.stack : e);
  process.exit(1);
});
