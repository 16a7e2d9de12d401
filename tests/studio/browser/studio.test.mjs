// The studio in a real browser: Debian's /usr/bin/chromium driven by playwright-core (which
// never downloads a browser). Draws a stroke with pointer events and sees one rod; plays and
// sees simulated time follow the wall clock and the picture change; drags a rod and sees it
// follow; saves the scene and runs it natively (`superclothoid simulate`), the trajectories
// equal to 1e-6 of the rod length over 1 s; no errors on the console. Then the real-time
// figures: 20 rods of N = 4, steps per second in the browser and natively.
//
// Screenshots go to $SUPERCLOTHOID_BUILD_DIR/studio/browser-test/.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { binary, build, check, failed, run, startStudio } from './common.mjs';

const CHROMIUM = process.env.SUPERCLOTHOID_CHROMIUM || '/usr/bin/chromium';
// The trajectories of the page's engine and the native one: the same sources, the same steps
// (advance lands on every frame time, as simulate does); they differ only by the compilers'
// floating point (wasm has no fused multiply-add, x86-64 GCC at -O2 contracts none either),
// so agreement to 1e-6 of the rod length is far looser than what is expected (~1e-12).
const TRAJECTORY_TOLERANCE = 1e-6;
// Simulated time against the wall clock while playing: a frame advances by its wall-clock
// interval, capped at 50 ms (MAX_FRAME_SECONDS); on this shared 2-core machine a frame can
// take longer, so the ratio must be near 1 from below, never above (time never runs ahead).
const REAL_TIME_MIN = 0.5, REAL_TIME_MAX = 1.05;
// The grabbed point ends within 35% of its start distance to the pointer: the engine caps the
// grab spring's stiffness where its explicit step stays stable (docs/DESIGN.md 14), so a
// clamped rod bent far from its rest shape holds the point a few cm short of the pointer.
const DRAG_FOLLOW = 0.35;

if (!fs.existsSync(path.join(build, 'studio', 'engine', 'engine.wasm'))) {
  console.log('studio browser tests skipped: the engine (build/studio/engine/engine.wasm) is not built (emscripten)');
  process.exit(0);
}
const shots = path.join(build, 'studio', 'browser-test');
fs.mkdirSync(shots, { recursive: true });
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'studio-browser-test-'));

const studio = await startStudio();
const browser = await chromium.launch({ executablePath: CHROMIUM, args: ['--no-sandbox'] });
const consoleErrors = [];
try {
  const page = await browser.newPage({ viewport: { width: 1200, height: 760 } });
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  await page.goto(studio.url);
  await page.waitForFunction(() => window.studio && window.studio.ready === true, null, { timeout: 60000 });
  check(true, 'window.studio.ready');

  // Four elements per stroke, no gust (the drag must act alone).
  await page.fill('#elements', '4');
  await page.dispatchEvent('#elements', 'change');
  await page.fill('#gust', '0');
  await page.dispatchEvent('#gust', 'change');

  const box = await page.locator('#sketch').boundingBox();
  const x0 = box.x + box.width * 0.45, y0 = box.y + box.height * 0.9;
  const strokeLength = box.height * 0.5;
  // A mouse stroke from the bottom up, bending right: pointer events from the mouse.
  const drawn = [[x0, y0]];
  await page.mouse.move(x0, y0);
  await page.mouse.down();
  for (let i = 1; i <= 40; ++i) {
    const u = i / 40;
    drawn.push([x0 + 0.25 * strokeLength * u * u, y0 - strokeLength * u]);
    await page.mouse.move(...drawn[drawn.length - 1]);
  }
  await page.mouse.up();
  let stats = await page.evaluate(() => window.studio.stats());
  check(stats.rods === 1, 'a stroke drawn with the mouse is one rod', JSON.stringify(stats));
  // The rod as it stands (inverse statics: as drawn) lies on the drawn polyline: the fit
  // (1 px RMS), the 4-element re-approximation of this parabola and the pixel grid of mouse
  // events are each below a pixel; 3 px says the page maps pixels <-> metres correctly (a
  // wrong sign or scale is off by tens of pixels).
  const SHAPE_TOLERANCE_PX = 3;
  const standing = await page.evaluate(() => window.studio.rodPoints(0));
  const toDrawn = (p) => {
    let best = Infinity;
    for (let i = 1; i < drawn.length; ++i) {
      const [ax, ay] = [drawn[i - 1][0] - box.x, drawn[i - 1][1] - box.y], [bx, by] = [drawn[i][0] - box.x, drawn[i][1] - box.y];
      const dx = bx - ax, dy = by - ay;
      const u = Math.max(0, Math.min(1, ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy)));
      best = Math.min(best, Math.hypot(p[0] - ax - u * dx, p[1] - ay - u * dy));
    }
    return best;
  };
  const shapeError = Math.max(...standing.map(toDrawn));
  check(shapeError < SHAPE_TOLERANCE_PX, 'the rod lies on the drawn stroke', `${shapeError.toFixed(2)} px at most`);
  // Speed is measured, not asserted (no timed tests): the figure goes to docs/PERFORMANCE.md.
  const fitFigures = { stroke: stats.fitMs, cold: stats.coldFitMs, warmUps: stats.warmUpFits, points: 41 };
  check(stats.fitMs !== null, 'the stroke is fitted on pointer-up', `${stats.fitMs?.toFixed(2)} ms`);

  // A pen stroke with pressure and a touch stroke (synthetic pointer events: Playwright's
  // mouse has no pointerType), then undo twice.
  const synthetic = ({ x, y, len, type, pressure, id }) => {
    const c = document.getElementById('sketch');
    const ev = (kind, px, py, p) => c.dispatchEvent(new PointerEvent(kind, {
      pointerId: id, pointerType: type, pressure: p, clientX: px, clientY: py, bubbles: true, isPrimary: true }));
    ev('pointerdown', x, y, pressure);
    for (let i = 1; i <= 30; ++i) ev('pointermove', x - 0.3 * len * i / 30, y - len * i / 30, pressure);
    ev('pointerup', x - 0.3 * len, y - len, 0);
  };
  await page.evaluate(synthetic, { x: box.x + box.width * 0.7, y: y0, len: strokeLength * 0.5, type: 'touch', pressure: 0.5, id: 9 });
  stats = await page.evaluate(() => window.studio.stats());
  check(stats.rods === 2, 'a touch stroke is a rod', JSON.stringify(stats));
  await page.click('#undo');
  await page.evaluate(synthetic, { x: box.x + box.width * 0.25, y: y0, len: strokeLength * 0.6, type: 'pen', pressure: 0.9, id: 7 });
  const scenePen = JSON.parse(await page.evaluate(() => window.studio.scene()));
  stats = await page.evaluate(() => window.studio.stats());
  check(stats.rods === 2 && scenePen.rods[1].width > scenePen.rods[0].width,
    'a pen stroke is a second rod, its pressure a wider line', `widths ${scenePen.rods.map((r) => r.width)}`);
  await page.click('#undo');
  stats = await page.evaluate(() => window.studio.stats());
  check(stats.rods === 1, 'undo removes it', JSON.stringify(stats));
  await page.screenshot({ path: path.join(shots, '1-drawn.png') });

  // Play: simulated time follows the wall clock, the picture changes.
  const pixels = () => page.evaluate(() => {
    const c = document.getElementById('sketch');
    return Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data.filter((_, i) => i % 4 === 0));
  });
  const before = await pixels();
  await page.click('#play');
  await page.waitForTimeout(400);
  const s1 = await page.evaluate(() => ({ ...window.studio.stats(), wall: performance.now() }));
  await page.waitForTimeout(1500);
  const s2 = await page.evaluate(() => ({ ...window.studio.stats(), wall: performance.now() }));
  const ratio = (s2.t - s1.t) / ((s2.wall - s1.wall) / 1000);
  check(ratio >= REAL_TIME_MIN && ratio <= REAL_TIME_MAX, 'playing: simulated time advances with the wall clock',
    `${(s2.t - s1.t).toFixed(3)} s simulated in ${((s2.wall - s1.wall) / 1000).toFixed(3)} s (t = ${s2.t.toFixed(3)} s), ${s2.framesPerSecond.toFixed(0)} frames/s`);
  const after = await pixels();
  let changed = 0;
  for (let i = 0; i < before.length; ++i) if (Math.abs(before[i] - after[i]) > 16) changed += 1;
  check(changed > 100, 'the picture changes while playing', `${changed} pixels`);
  await page.screenshot({ path: path.join(shots, '2-playing.png') });

  // Drag the rod's tip toward a reachable point to its right while playing.
  const pts = await page.evaluate(() => window.studio.rodPoints(0));
  const base = pts[0], tip = pts[pts.length - 1];
  const rect = await page.locator('#sketch').boundingBox();
  const L = strokeLength;
  const target = [base[0] + 0.55 * L, base[1] - 0.6 * L];
  const startDistance = Math.hypot(tip[0] - target[0], tip[1] - target[1]);
  await page.mouse.move(rect.x + tip[0], rect.y + tip[1]);
  await page.mouse.down();
  for (let i = 1; i <= 15; ++i) {
    const u = i / 15;
    await page.mouse.move(rect.x + tip[0] + u * (target[0] - tip[0]), rect.y + tip[1] + u * (target[1] - tip[1]));
    await page.waitForTimeout(30);
  }
  await page.waitForTimeout(1200);
  await page.screenshot({ path: path.join(shots, '3-dragged.png') });
  const dragged = await page.evaluate(() => window.studio.rodPoints(0));
  const grabbed = dragged.reduce((best, p) => (Math.hypot(p[0] - target[0], p[1] - target[1]) < Math.hypot(best[0] - target[0], best[1] - target[1]) ? p : best));
  const endDistance = Math.hypot(grabbed[0] - target[0], grabbed[1] - target[1]);
  check(endDistance < DRAG_FOLLOW * startDistance, 'a dragged rod follows the pointer',
    `${startDistance.toFixed(1)} px -> ${endDistance.toFixed(1)} px`);
  await page.mouse.up();
  await page.click('#play');  // pause

  // Save the scene, run it natively, compare trajectories over 1 s.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#save')]);
  const sceneFile = path.join(tmp, 'scene.json');
  await download.saveAs(sceneFile);
  const saved = JSON.parse(fs.readFileSync(sceneFile, 'utf8'));
  check(saved.rods.length === 1 && saved.rods[0].elements === 4, 'Save downloads the scene', `${saved.rods.length} rod(s)`);
  const N = saved.rods[0].elements, perElement = 8;
  const web = await page.evaluate(({ spe }) => window.studio.trajectory(1.0, spe), { spe: perElement });
  const trajFile = path.join(tmp, 'trajectory.json');
  const sim = await run(binary, ['simulate', sceneFile, '--duration', '1', '-k', String(N * perElement + 1), '-o', trajFile, '-q']);
  if (check(sim.code === 0 && !web.error, 'the saved scene runs natively and in the page', sim.err.trim() || web.error || '')) {
    const native = JSON.parse(fs.readFileSync(trajFile, 'utf8'));
    const pointsOf = (rod) => rod.points;
    let length = 0;
    const p0 = pointsOf(native.frames[0].rods[0]);
    for (let i = 1; i < p0.length; ++i) length += Math.hypot(p0[i][0] - p0[i - 1][0], p0[i][1] - p0[i - 1][1]);
    let worst = 0, timeError = 0;
    const frames = Math.min(native.frames.length, web.frames.length);
    for (let f = 0; f < frames; ++f) {
      timeError = Math.max(timeError, Math.abs(native.frames[f].t - web.frames[f].t));
      const a = pointsOf(native.frames[f].rods[0]), b = web.frames[f].rods[0];
      for (let i = 0; i < a.length; ++i) worst = Math.max(worst, Math.hypot(a[i][0] - b[i][0], a[i][1] - b[i][1]));
    }
    check(native.frames.length === web.frames.length && timeError < 1e-12, 'the same frames (t = 0, 1/30, ... 1 s)',
      `${native.frames.length} native, ${web.frames.length} page`);
    check(worst <= TRAJECTORY_TOLERANCE * length, 'page and native trajectories agree over 1 s',
      `max |r_page - r_native| = ${(worst / length).toExponential(2)} L (L = ${length.toFixed(4)} m), ${web.steps} steps vs ${native.stats.steps}`);
  }

  // Load a scene through the hook, and an invalid one (the reader's error line, nothing lost).
  const badError = await page.evaluate(() => window.studio.loadScene('{"rods": [{"points": [[0,0],[1,0]], "material": {"EI": -1}}]}'));
  check(/\$\.rods\[0\]\.material\.EI/.test(badError) && (await page.evaluate(() => window.studio.stats())).rods === 1,
    'loadScene of a bad scene: the error line, the scene kept', badError);

  // Real time: 20 rods of N = 4 (the figure), playing for 4 s.
  const rods = [];
  for (let i = 0; i < 20; ++i) {
    const x = 0.05 + 0.045 * i;
    rods.push({ name: `r${i}`, points: [[x, 0.05], [x + 0.02, 0.2], [x + 0.05, 0.32]], elements: 4,
      material: { EI: 0.0015, rhoS: 0.02, damping: 0.01, air: 0.02 }, rest: 'inverse-statics' });
  }
  const bench = { gravity: [0, -9.81], duration: 4, dt: 0.005, adaptive: true, fps: 30, pixels_per_meter: 1200,
    width: 1100, height: 480, rods };
  const loadError = await page.evaluate((s) => window.studio.loadScene(JSON.stringify(s)), bench);
  check(loadError === '', 'loadScene of 20 rods of N = 4', loadError);
  // Every rod gets the page's gust (animate's, 0.3 x weight over [0.3, 1.3] s).
  await page.fill('#gust', '0.3');
  await page.dispatchEvent('#gust', 'change');
  await page.click('#play');
  await page.waitForTimeout(500);
  const b1 = await page.evaluate(() => ({ ...window.studio.stats(), wall: performance.now() }));
  await page.waitForTimeout(3000);
  const b2 = await page.evaluate(() => ({ ...window.studio.stats(), wall: performance.now() }));
  await page.screenshot({ path: path.join(shots, '4-twenty-rods.png') });
  await page.click('#play');
  const benchFile = path.join(tmp, 'bench.json');
  fs.writeFileSync(benchFile, await page.evaluate(() => window.studio.scene()));
  const nativeBench = await run(binary, ['simulate', benchFile, '-o', path.join(tmp, 'bench-trajectory.json'), '-q']);
  const nb = JSON.parse(fs.readFileSync(path.join(tmp, 'bench-trajectory.json'), 'utf8')).stats;
  const realTime = (b2.t - b1.t) / ((b2.wall - b1.wall) / 1000);
  const pageSps = (b2.steps - b1.steps) / ((b2.wall - b1.wall) / 1000);
  console.log(`real time, 20 rods of N = 4: ${b2.framesPerSecond.toFixed(1)} frames/s, ${realTime.toFixed(3)} simulated s per wall s, ` +
    `engine ${b2.stepsPerSecond.toFixed(0)} steps/s while stepping (${pageSps.toFixed(0)} steps per wall s: ` +
    `${(100 * pageSps / b2.stepsPerSecond).toFixed(0)}% of the wall time in the engine; ` +
    `a frame's stepping and drawing ${b2.frameWorkMs.toFixed(2)} ms of the 16.7 ms of a 60 Hz frame); ` +
    `native simulate ${nativeBench.code === 0 ? (nb.steps / nb.cpu_s).toFixed(0) : '?'} steps/s (${nb.steps} steps, ${nb.cpu_s.toFixed(3)} s CPU, 4 s)`);
  console.log(`fit on pointer-up: ${fitFigures.stroke.toFixed(2)} ms for a ${fitFigures.points}-point mouse stroke ` +
    `(the first start-up fit, the cold call: ${fitFigures.cold.toFixed(1)} ms; ${fitFigures.warmUps} start-up fits)`);
  check(consoleErrors.length === 0, 'no errors on the console', consoleErrors.join(' | '));
} finally {
  await browser.close();
  await studio.stop();
  fs.rmSync(tmp, { recursive: true, force: true });
}
if (failed()) { console.log(`${failed()} check(s) failed`); process.exit(1); }
console.log('studio in the browser: all checks passed');
