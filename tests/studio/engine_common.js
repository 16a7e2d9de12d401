// Shared by the node tests of the studio engine (tests/studio/engine_*.js; docs/DESIGN.md, 14):
// the WebAssembly module, the native probe (studio/engine/engine_probe.cpp) and the scenes.
//
// Every test takes the native build directory as its first argument: the WebAssembly files
// are in BUILD/studio/engine/ (scripts/build copies them there), the probe is
// BUILD/studio/engine/engine_probe. Exit code 77 means "skipped" (CTest SKIP_RETURN_CODE).
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { execFileSync } = require('child_process');

const SKIP = 77;

function buildDir() {
  const dir = process.argv[2];
  if (!dir) {
    console.error('usage: node ' + path.basename(process.argv[1]) + ' BUILD_DIR');
    process.exit(2);
  }
  return path.resolve(dir);
}

// The module, or a skip (exit 77) with one line when the WebAssembly build is absent.
async function loadEngine(build) {
  const js = path.join(build, 'studio', 'engine', 'engine.js');
  if (!fs.existsSync(js) || !fs.existsSync(path.join(build, 'studio', 'engine', 'engine.wasm'))) {
    console.log('skipped: no ' + js + ' (scripts/build makes it when emcc is installed)');
    process.exit(SKIP);
  }
  const create = require(js);
  return create();
}

function probePath(build) {
  return path.join(build, 'studio', 'engine', 'engine_probe');
}

// Runs the native probe; its stdout parsed as JSON.
function probe(build, args) {
  const out = execFileSync(probePath(build), args, { encoding: 'utf8', maxBuffer: 1 << 28 });
  return JSON.parse(out);
}

function tempFile(name, text) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'sc-engine-'));
  const file = path.join(dir, name);
  fs.writeFileSync(file, text);
  return file;
}

// A stroke of `n` points: a wavy line in sketch pixels (y down), the size of a pointer stroke.
function wavyStroke(n) {
  const points = [];
  for (let i = 0; i < n; ++i) {
    const t = i / (n - 1);
    points.push([40 + 400 * t, 200 + 60 * Math.sin(5 * t) + 20 * Math.cos(13 * t)]);
  }
  return points;
}

// `count` hanging rods of `elements` super-clothoid elements, clamped at the top, drawn bent
// (rest as drawn) and pushed sideways by a gust: a scene that keeps moving for the second
// the tests and the benchmark run (docs/PERFORMANCE.md, the studio engine).
function rowScene(count, elements, integrator) {
  const rods = [];
  for (let i = 0; i < count; ++i) {
    const x = 0.1 + 0.05 * i;
    rods.push({
      name: 'rod' + i,
      points: [[x, 0.5], [x + 0.02, 0.4], [x + 0.01, 0.3], [x + 0.04, 0.22]],
      model: 'super-clothoid',
      elements,
      material: { EI: 2e-4, rhoS: 0.02, damping: 0.01, air: 0.01 },
      left_end: { position: 'clamped', angle: 'clamped' },
    });
  }
  const scene = {
    gravity: [0, -9.81],
    duration: 2,
    dt: 0.004,
    adaptive: true,
    fps: 30,
    pixels_per_meter: 1000,
    width: 1200,
    height: 600,
    rods,
    forces: rods.map((r) => ({ type: 'gust', rod: r.name, force: [0.05, 0], from: 0, to: 0.5 })),
  };
  if (integrator) scene.integrator = integrator;
  return scene;
}

module.exports = { SKIP, buildDir, loadEngine, probe, probePath, tempFile, wavyStroke, rowScene };
