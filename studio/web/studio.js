// The studio page (docs/DESIGN.md 15): draw strokes, fit them on pointer-up with the engine's
// fitter, simulate them in real time on the WebAssembly engine (the native sources built with
// emscripten, docs/DESIGN.md 14), grab and drag rods, save / load the command line's scene,
// import SVG and export frames / MP4 through the native server's jobs.
//
// Test hooks (stable): canvas #sketch, button #play, window.studio.ready, .stats(),
// .scene() (the scene JSON text), .loadScene(json) ("" or the error line).
import { discreteCurvature, pointAt, sampleCurve, curveToWorld } from './curve.js';
import { PALETTE, STROKE_DEFAULTS, buildScene, emptyState, stateFromScene } from './scene.js';

const $ = (id) => document.getElementById(id);
const canvas = $('sketch');
const ctx = canvas.getContext('2d');
const statusLine = $('status');

const FIT_TOLERANCE = 1.0;      // px: animate's default (--tolerance)
const PICK_RADIUS_PX = 14;      // css px around a rod that grabs it
const MAX_FRAME_SECONDS = 0.05; // a slow frame advances at most this much (then real time slips)
const GRAB_STIFFNESS = 100;     // the grab spring: 100 x the rod's tip stiffness 3 EI / L^3,
const GRAB_RATE = 400;          // plus 400 1/s^2 x its mass (N/m), so the grabbed point sits
                                // within ~1% of the pointer (the engine caps k for stability)

let M = null;          // the engine module
let sim = null;        // M.Simulation
let state = null;      // scene.js state
let scene = null;      // the built scene (the JSON the engine runs)
let loadedOk = false;  // the scene is loaded in the engine
let playing = false;
let undoStack = [];
let settings = { ...STROKE_DEFAULTS };
let selected = -1;     // index into scene.rods
let drawing = null;    // the stroke being drawn: {id, points, pressures, type}
let grab = null;       // {pointerId}
let lastFrame = 0;
let fitMs = [];
let warmUpMs = null;   // the first start-up fit (the cold call), ms
let warmUpCalls = 0;
const perf = { window: [], frameTimes: [], work: [] };
let serverInfo = { ffmpeg: false };

// ---------------------------------------------------------------- status and hooks
function say(text, isError = false) {
  statusLine.textContent = text;
  statusLine.classList.toggle('error', isError);
  if (isError) console.warn(text);  // a warning, not an error: bad input is not a page fault
}

window.studio = {
  ready: false,
  stats() {
    const window_ = perf.window;
    let sps = 0;
    if (window_.length > 1) {
      const steps = window_.reduce((a, w) => a + w.steps, 0);
      const secs = window_.reduce((a, w) => a + w.seconds, 0);
      sps = secs > 0 ? steps / secs : 0;
    }
    const ft = perf.frameTimes;
    const fps = ft.length > 1 ? (ft.length - 1) / ((ft[ft.length - 1] - ft[0]) / 1000) : 0;
    return {
      rods: loadedOk ? sim.rodCount() : 0,
      t: loadedOk ? sim.time() : 0,
      steps: loadedOk ? sim.steps() : 0,
      stepsPerSecond: sps,
      framesPerSecond: fps,
      fitMs: fitMs.length ? fitMs[fitMs.length - 1] : null,
      coldFitMs: warmUpMs,
      warmUpFits: warmUpCalls,
      frameWorkMs: perf.work.length ? perf.work.reduce((a, b) => a + b, 0) / perf.work.length : 0,
      playing,
    };
  },
  scene() { return JSON.stringify(scene); },
  // For the browser tests: rod i's centreline now, in canvas css px.
  rodPoints(i) {
    if (!loadedOk) return [];
    const v = view();
    return Array.from(pairs(sim.centreline(i, 8))).map(([x, y]) => v.toCanvas(x, y));
  },
  // For the browser tests: the current scene run from t = 0 for `duration` s on a second
  // engine instance (the page's is left alone), every rod's centreline (world m,
  // samplesPerElement per element plus the tip) at t = 0, 1/fps, ... and `duration`.
  trajectory(duration, samplesPerElement) {
    const other = new M.Simulation();
    try {
      const error = other.load(JSON.stringify(scene));
      if (error) return { error };
      const fps = scene.fps || 30;
      const frames = [];
      const record = () => {
        const rods = [];
        for (let i = 0; i < other.rodCount(); ++i) rods.push(Array.from(pairs(other.centreline(i, samplesPerElement))));
        frames.push({ t: other.time(), rods });
      };
      record();
      for (let k = 1; ; ++k) {
        const target = Math.min(duration, k / fps);
        const e = other.advance(target - other.time());
        if (e) return { error: e };
        record();
        if (target >= duration) break;
      }
      return { frames, steps: other.steps() };
    } finally {
      other.delete();
    }
  },
  loadScene(json) {
    let parsed;
    try {
      parsed = typeof json === 'string' ? JSON.parse(json) : json;
    } catch (e) {
      return `scene: not JSON: ${e.message}`;
    }
    return loadSceneObject(parsed, 'scene');
  },
};

// ---------------------------------------------------------------- view: world <-> canvas
function cssSize() {
  const r = canvas.getBoundingClientRect();
  return { w: r.width, h: r.height };
}

// The page (the drawing's canvas, or the scene's view) fitted into the canvas.
function view() {
  const { w, h } = cssSize();
  let xmin, ymin, xmax, ymax;
  if (state.page.derived && loadedOk) {
    const v = JSON.parse(sim.viewJson());
    ({ xmin, ymin, xmax, ymax } = v);
  } else {
    xmin = 0; ymin = 0; xmax = state.page.width / state.page.ppm; ymax = state.page.height / state.page.ppm;
  }
  const scale = Math.min(w / (xmax - xmin), h / (ymax - ymin));
  const ox = (w - scale * (xmax - xmin)) / 2, oy = (h - scale * (ymax - ymin)) / 2;
  return {
    scale, xmin, ymin, xmax, ymax,
    toCanvas: (x, y) => [ox + (x - xmin) * scale, oy + (ymax - y) * scale],
    toWorld: (cx, cy) => [xmin + (cx - ox) / scale, ymax - (cy - oy) / scale],
  };
}

// Canvas css px -> the page's sketch px (y down), where strokes are fitted.
function toPagePx(cx, cy) {
  const [x, y] = view().toWorld(cx, cy);
  return [x * state.page.ppm, state.page.height - y * state.page.ppm];
}

// ---------------------------------------------------------------- scene management
function snapshot() {
  undoStack.push(JSON.stringify({ state, settings, selected }));
  if (undoStack.length > 200) undoStack.shift();
  $('undo').disabled = false;
}

function undo() {
  if (!undoStack.length) return;
  const prev = JSON.parse(undoStack.pop());
  state = prev.state; settings = prev.settings; selected = prev.selected;
  $('undo').disabled = undoStack.length === 0;
  rebuild();
  showSettings();
}

// Builds the scene from the state and loads it in the engine (t = 0).
function rebuild() {
  scene = buildScene(state);
  loadedOk = false;
  perf.window = [];
  perf.work = [];
  if (scene.rods.length > 0) {
    const error = sim.load(JSON.stringify(scene));
    if (error) {
      say(error, true);
      setPlaying(false);
    } else {
      loadedOk = true;
    }
  }
  refreshRodList();
  updateButtons();
  draw();
  return loadedOk ? '' : (scene.rods.length ? 'error' : '');
}

function loadSceneObject(parsed, source) {
  if (!parsed || typeof parsed !== 'object' || Array.isArray(parsed)) return `${source}: expected a scene object`;
  const { w, h } = cssSize();
  const candidate = stateFromScene(parsed, { width: w, height: h });
  const probe = buildScene(candidate);
  const error = probe.rods.length ? sim.load(JSON.stringify(probe)) : `${source}: $.rods: expected at least one rod`;
  if (error) {
    if (loadedOk) sim.load(JSON.stringify(scene));  // back to what was there
    say(error, true);
    return error;
  }
  snapshot();
  state = candidate;
  selected = scene && scene.rods.length ? 0 : -1;
  rebuild();
  say(`Loaded ${source}: ${scene.rods.length} rod(s).`);
  return '';
}

function refreshRodList() {
  const select = $('rod-select');
  select.innerHTML = '';
  const items = scene.rods.map((r, i) => ({ label: r.name, value: `rod:${i}` }));
  state.strokes.forEach((s, i) => {
    if (s.settings.role === 'static') items.push({ label: `${s.name} (static)`, value: `stroke:${i}` });
  });
  for (const it of items) {
    const o = document.createElement('option');
    o.value = it.value; o.textContent = it.label;
    select.appendChild(o);
  }
  if (selected >= 0 && selected < items.length) select.selectedIndex = selected;
  else if (items.length) { selected = items.length - 1; select.selectedIndex = selected; }
}

// The selected entry: a drawn stroke (its settings) or a rod of the base scene.
function selectedTarget() {
  const v = $('rod-select').value;
  if (!v) return null;
  const [kind, idx] = v.split(':');
  const i = Number(idx);
  if (kind === 'stroke') return { stroke: state.strokes[i] };
  const rod = scene.rods[i];
  const stroke = state.strokes.find((s) => s.name === rod.name);
  if (stroke) return { stroke };
  const baseRod = state.base && state.base.rods.find((r) => r.name === rod.name);
  return baseRod ? { baseRod } : null;
}

function showSettings() {
  const t = selectedTarget();
  let s = settings;
  if (t?.stroke) s = t.stroke.settings;
  else if (t?.baseRod) {
    const r = t.baseRod;
    s = { ...settings, role: 'rod', model: r.model || 'super-clothoid', elements: r.elements || null,
      EI: r.material?.EI ?? 0.001, rhoS: r.material?.rhoS ?? 0.01, damping: r.material?.damping ?? 0 };
  }
  $('role').value = s.role;
  $('model').value = s.model;
  $('elements').value = s.elements || '';
  $('clamp').value = s.clamp;
  $('stiffness').value = s.EI;
  $('weight').value = s.rhoS;
  $('damping').value = s.damping;
  $('role').disabled = !!t?.baseRod;
  $('clamp').disabled = !!t?.baseRod;
  $('gravity').value = state.world.gravity;
  $('wind').value = state.world.wind;
  $('gust').value = state.world.gust;
}

function readSettingsForm() {
  const num = (id, fallback) => {
    const v = Number($(id).value);
    return Number.isFinite(v) && v > 0 ? v : fallback;
  };
  const elements = Math.round(Number($('elements').value));
  return {
    ...settings,
    role: $('role').value,
    model: $('model').value,
    elements: Number.isFinite(elements) && elements >= 1 ? elements : null,
    clamp: $('clamp').value,
    EI: num('stiffness', STROKE_DEFAULTS.EI),
    rhoS: num('weight', STROKE_DEFAULTS.rhoS),
    damping: Math.max(0, Number($('damping').value) || 0),
  };
}

function onSettingsChange() {
  snapshot();
  const next = readSettingsForm();
  const t = selectedTarget();
  if (t?.stroke) {
    const refit = t.stroke.settings.clamp === 'last' !== (next.clamp === 'last');
    t.stroke.settings = { ...next };
    if (refit) refitStroke(t.stroke);
  } else if (t?.baseRod) {
    const r = t.baseRod;
    r.model = next.model;
    if (next.elements) r.elements = next.elements; else delete r.elements;
    r.material = { ...(r.material || {}), EI: next.EI, rhoS: next.rhoS, damping: next.damping };
  }
  settings = { ...next };
  rebuild();
}

function onWorldChange() {
  snapshot();
  const num = (id) => (Number.isFinite(Number($(id).value)) ? Number($(id).value) : 0);
  state.world = { gravity: num('gravity'), wind: num('wind'), gust: Math.max(0, num('gust')) };
  rebuild();
}

// ---------------------------------------------------------------- fitting
function fit(points) {
  const t0 = performance.now();
  const reply = JSON.parse(M.fitStroke(JSON.stringify(points),
    JSON.stringify({ model: 'clothoid', tolerance: FIT_TOLERANCE })));
  const ms = performance.now() - t0;
  fitMs.push(ms);
  if (!reply.ok) throw new Error(reply.error);
  return { curve: reply.curve, rmsPx: reply.rmsPx, ms };
}

function refitStroke(stroke) {
  const pts = stroke.settings.clamp === 'last' ? [...stroke.input].reverse() : stroke.input;
  stroke.curve = fit(pts).curve;
}

function finishStroke(d) {
  // Points closer than 0.5 px to the previous one add nothing but noise to the fit.
  const pts = [];
  for (const p of d.points) {
    const q = pts[pts.length - 1];
    if (!q || Math.hypot(p[0] - q[0], p[1] - q[1]) >= 0.5) pts.push(p);
  }
  if (pts.length < 3) return;
  const pressure = d.type === 'pen' && d.pressures.length
    ? d.pressures.reduce((a, b) => a + b, 0) / d.pressures.length : 0.5;
  const stroke = {
    wantedName: `stroke${state.strokes.length}`,
    name: `stroke${state.strokes.length}`,
    input: pts,
    settings: { ...readSettingsForm() },
    color: PALETTE[(scene.rods.length + state.strokes.length) % PALETTE.length],
    width: Math.round(4 * (0.5 + pressure) * 10) / 10,  // a pen's pressure sets the drawn width
  };
  let result;
  try {
    const fitInput = stroke.settings.clamp === 'last' ? [...pts].reverse() : pts;
    result = fit(fitInput);
  } catch (e) {
    say(e.message, true);
    return;
  }
  snapshot();
  stroke.curve = result.curve;
  state.strokes.push(stroke);
  selected = Number.MAX_SAFE_INTEGER;  // the new one (refreshRodList takes the last)
  if (!rebuild()) {
    const rod = scene.rods.find((r) => r.name === stroke.name);
    say(`${stroke.name}: fitted in ${result.ms.toFixed(2)} ms, ${result.curve.lengths.length} clothoid element(s), ` +
      `RMS ${result.rmsPx.toFixed(2)} px${rod ? `; the rod has ${rod.elements || result.curve.lengths.length} ${rod.model} element(s)` : ' (static)'}.`);
  }
  showSettings();
}

// ---------------------------------------------------------------- pointer input
function canvasPoint(e) {
  const r = canvas.getBoundingClientRect();
  return [e.clientX - r.left, e.clientY - r.top];
}

canvas.addEventListener('pointerdown', (e) => {
  if (!M || drawing || grab) return;
  try { canvas.setPointerCapture(e.pointerId); } catch (err) { /* a synthetic pointer */ }
  const [cx, cy] = canvasPoint(e);
  if (playing && loadedOk) {
    const v = view();
    const [x, y] = v.toWorld(cx, cy);
    const hit = sim.pick(x, y, PICK_RADIUS_PX / v.scale);
    if (hit) {
      const h = JSON.parse(hit);
      const rod = scene.rods[h.rod];
      const pts = Array.from(pairs(sim.centreline(h.rod, 8)));
      let length = 0;
      for (let i = 1; i < pts.length; ++i) length += Math.hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]);
      const mass = (rod.material?.rhoS ?? 0.01) * length;
      const bending = 3 * (rod.material?.EI ?? 0.001) / length ** 3;  // a cantilever's tip
      const error = sim.grab(h.rod, h.s, x, y, GRAB_STIFFNESS * bending + GRAB_RATE * mass);
      if (error) { say(error, true); return; }
      grab = { pointerId: e.pointerId, rod: h.rod, target: [x, y] };
      canvas.style.cursor = 'grabbing';
      return;
    }
  }
  drawing = { id: e.pointerId, points: [toPagePx(cx, cy)], screen: [[cx, cy]], pressures: [e.pressure], type: e.pointerType };
});

canvas.addEventListener('pointermove', (e) => {
  if (grab && e.pointerId === grab.pointerId) {
    const [x, y] = view().toWorld(...canvasPoint(e));
    grab.target = [x, y];
    sim.drag(x, y);
    return;
  }
  if (!drawing || e.pointerId !== drawing.id) return;
  const events = e.getCoalescedEvents ? e.getCoalescedEvents() : [e];
  for (const ev of events.length ? events : [e]) {
    const [cx, cy] = canvasPoint(ev);
    drawing.points.push(toPagePx(cx, cy));
    drawing.screen.push([cx, cy]);
    if (drawing.type === 'pen') drawing.pressures.push(ev.pressure);
  }
  if (!playing) draw();
});

function endPointer(e) {
  if (grab && e.pointerId === grab.pointerId) {
    sim.release();
    grab = null;
    canvas.style.cursor = '';
    return;
  }
  if (!drawing || e.pointerId !== drawing.id) return;
  const d = drawing;
  drawing = null;
  if (e.type === 'pointerup') finishStroke(d);
  draw();
}
canvas.addEventListener('pointerup', endPointer);
canvas.addEventListener('pointercancel', endPointer);

// ---------------------------------------------------------------- drawing
function drawPolyline(v, pts, close = false) {
  ctx.beginPath();
  pts.forEach(([x, y], i) => {
    const [cx, cy] = v.toCanvas(x, y);
    if (i === 0) ctx.moveTo(cx, cy); else ctx.lineTo(cx, cy);
  });
  if (close) ctx.closePath();
}

function drawShape(v, shape, rodPoints) {
  const paint = shape.paint || {};
  let transform = (p) => p;
  if (shape.attachment && rodPoints) {
    const i = scene.rods.findIndex((r) => r.name === shape.attachment.rod);
    if (i >= 0 && rodPoints[i]) {
      const a = shape.attachment;
      const at = pointAt(rodPoints[i], a.s);
      const d = at.angle - a.angle, c = Math.cos(d), s = Math.sin(d);
      transform = ([x, y]) => {
        const dx = x - a.anchor[0], dy = y - a.anchor[1];
        return [at.x + c * dx - s * dy, at.y + s * dx + c * dy];
      };
    }
  }
  for (const path of shape.paths || []) {
    drawPolyline(v, path.points.map(transform), path.closed);
    if (paint.fill) { ctx.fillStyle = paint.fill; ctx.globalAlpha = (paint.fill_opacity ?? 1) * (paint.opacity ?? 1); ctx.fill(); }
    if (paint.stroke) {
      ctx.strokeStyle = paint.stroke;
      ctx.globalAlpha = (paint.stroke_opacity ?? 1) * (paint.opacity ?? 1);
      ctx.lineWidth = Math.max(0.5, (paint.stroke_width ?? 1) * v.scale / (scene.pixels_per_meter || 1000));
      ctx.lineCap = paint.cap || 'butt'; ctx.lineJoin = paint.join || 'miter';
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
  }
}

function draw() {
  const dpr = window.devicePixelRatio || 1;
  const { w, h } = cssSize();
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr); canvas.height = Math.round(h * dpr);
  }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.fillStyle = '#d8d5cc';
  ctx.fillRect(0, 0, w, h);
  if (!state) return;
  const v = view();
  const [px0, py0] = v.toCanvas(v.xmin, v.ymax);
  const [px1, py1] = v.toCanvas(v.xmax, v.ymin);
  ctx.fillStyle = scene?.render?.page_color || scene?.render?.style?.background_color || '#ffffff';
  ctx.fillRect(px0, py0, px1 - px0, py1 - py0);
  const ppm = scene?.pixels_per_meter || state.page.ppm;

  // Ground and obstacles.
  if (scene && scene.ground !== undefined && scene.ground !== false) {
    const gy = typeof scene.ground === 'number' ? scene.ground : (scene.ground.y ?? 0);
    const [, cy] = v.toCanvas(0, gy);
    ctx.fillStyle = '#8c7861';
    ctx.fillRect(px0, cy, px1 - px0, Math.max(0, py1 - cy));
  }
  for (const o of scene?.obstacles || []) {
    if (o.visible === false) continue;  // a drawn shape made an obstacle: its shape is drawn
    ctx.fillStyle = '#737380'; ctx.strokeStyle = '#737380';
    if (o.type === 'polygon') {
      drawPolyline(v, o.points, true); ctx.fill('evenodd');
    } else if (o.type === 'circle') {
      const [cx, cy] = v.toCanvas(o.center[0], o.center[1]);
      ctx.beginPath(); ctx.arc(cx, cy, o.radius * v.scale, 0, 2 * Math.PI); ctx.fill();
    } else if (o.type === 'segment') {
      ctx.lineWidth = 4; drawPolyline(v, [o.a, o.b]); ctx.stroke();
    }
  }

  // Rods (the engine's centrelines) and the shapes riding on them.
  const rodPoints = [];
  if (loadedOk) {
    for (let i = 0; i < sim.rodCount(); ++i) rodPoints.push(Array.from(pairs(sim.centreline(i, 8))));
  }
  for (const shape of scene?.render?.shapes || []) drawShape(v, shape, rodPoints);
  const selectedValue = $('rod-select').value;
  rodPoints.forEach((pts, i) => {
    const rod = scene.rods[i];
    ctx.strokeStyle = rod.color || rod.paint?.stroke || PALETTE[i % PALETTE.length];
    ctx.lineWidth = Math.max(1, (rod.width || rod.paint?.stroke_width || 4) * v.scale / ppm);
    ctx.lineCap = 'round'; ctx.lineJoin = 'round';
    drawPolyline(v, pts); ctx.stroke();
    if (selectedValue === `rod:${i}` && !playing) {
      ctx.fillStyle = ctx.strokeStyle;
      const [cx, cy] = v.toCanvas(pts[0][0], pts[0][1]);
      ctx.beginPath(); ctx.arc(cx, cy, 4, 0, 2 * Math.PI); ctx.fill();
    }
    // A rigid chain's curvature is all at its joints: no comb.
    if ($('comb').checked && rod.model !== 'rigid-chain' && rod.model !== 'polyline') drawComb(v, pts);
  });

  // The drawn input and its fitted spline, while paused.
  if ($('show-input').checked && !playing) {
    for (const s of state.strokes) {
      ctx.fillStyle = 'rgba(0,0,0,0.35)';
      for (const [x, y] of s.input) {
        const [cx, cy] = v.toCanvas(x / state.page.ppm, (state.page.height - y) / state.page.ppm);
        ctx.fillRect(cx - 1, cy - 1, 2, 2);
      }
      const curve = curveToWorld(s.curve, state.page.ppm, state.page.height);
      ctx.strokeStyle = 'rgba(0,0,0,0.55)'; ctx.lineWidth = 1; ctx.setLineDash([4, 3]);
      drawPolyline(v, sampleCurve(curve, 16)); ctx.stroke(); ctx.setLineDash([]);
    }
  }
  if (grab) {
    const [cx, cy] = v.toCanvas(grab.target[0], grab.target[1]);
    ctx.strokeStyle = '#e63946'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.arc(cx, cy, 6, 0, 2 * Math.PI); ctx.stroke();
  }
  if (drawing) {
    ctx.strokeStyle = '#333'; ctx.lineWidth = 2; ctx.lineCap = 'round';
    ctx.beginPath();
    drawing.screen.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.stroke();
  }
}

function* pairs(flat) {
  for (let i = 0; i + 1 < flat.length; i += 2) yield [flat[i], flat[i + 1]];
}

// The curvature comb: hairs along the normal, length proportional to the curvature (the
// renderer's comb_scale, 3000 px^2 per 1/px, in page px).
function drawComb(v, pts) {
  const combScale = scene?.render?.style?.comb_scale || 3000;
  const ppm = scene?.pixels_per_meter || state.page.ppm;
  const k = discreteCurvature(pts);
  ctx.strokeStyle = 'rgba(230,57,70,0.7)'; ctx.lineWidth = 1;
  ctx.beginPath();
  const tips = [];
  for (const { point, kappa, normal } of k) {
    const len = -kappa / ppm * combScale / ppm;  // m: kappa (1/m) -> 1/px, x px^2 -> px -> m
    const tip = [point[0] + normal[0] * len, point[1] + normal[1] * len];
    const [ax, ay] = v.toCanvas(point[0], point[1]);
    const [bx, by] = v.toCanvas(tip[0], tip[1]);
    ctx.moveTo(ax, ay); ctx.lineTo(bx, by);
    tips.push(tip);
  }
  ctx.stroke();
  if (tips.length > 1) { drawPolyline(v, tips); ctx.stroke(); }
}

// ---------------------------------------------------------------- the loop
function setPlaying(on) {
  playing = on && loadedOk;
  $('play').textContent = playing ? 'Pause' : 'Play';
  $('play').classList.toggle('playing', playing);
  lastFrame = performance.now();
  if (!playing && grab) { sim.release(); grab = null; }
  draw();
}

function frame(now) {
  requestAnimationFrame(frame);
  if (!playing || !loadedOk) return;
  const wall = Math.min(MAX_FRAME_SECONDS, Math.max(0, (now - lastFrame) / 1000));
  lastFrame = now;
  const steps0 = sim.steps();
  const t0 = performance.now();
  const error = sim.advance(wall);
  const spent = (performance.now() - t0) / 1000;
  perf.window.push({ steps: sim.steps() - steps0, seconds: spent });
  if (perf.window.length > 60) perf.window.shift();
  perf.frameTimes.push(now);
  if (perf.frameTimes.length > 61) perf.frameTimes.shift();
  if (error) {
    say(error, true);
    setPlaying(false);
  }
  draw();
  perf.work.push(performance.now() - t0);  // the frame's work: stepping and drawing
  if (perf.work.length > 60) perf.work.shift();
  const s = window.studio.stats();
  $('stats').textContent = `t ${s.t.toFixed(2)} s · ${s.rods} rods · ${Math.round(s.stepsPerSecond)} steps/s · ${s.framesPerSecond.toFixed(0)} fps`;
}

// ---------------------------------------------------------------- buttons, files, jobs
function updateButtons() {
  const has = loadedOk;
  $('play').disabled = !has;
  $('reset').disabled = !has;
  $('save').disabled = !scene || scene.rods.length === 0;
  $('clear').disabled = !scene || (scene.rods.length === 0 && !(scene.render?.shapes?.length));
  $('export-mp4').disabled = !has || !serverInfo.ffmpeg;
  $('export-frames').disabled = !has || !serverInfo.online;
}

function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

async function exportJob(format) {
  say(`Rendering ${format === 'mp4' ? 'the MP4' : 'the frames'} with the native pipeline...`);
  $('export-mp4').disabled = true; $('export-frames').disabled = true;
  try {
    const res = await fetch(`/api/render?format=${format}`, { method: 'POST', body: JSON.stringify(scene), headers: { 'Content-Type': 'application/json' } });
    if (!res.ok) {
      const reply = await res.json().catch(() => ({ error: res.statusText }));
      say(reply.error || res.statusText, true);
      return;
    }
    download(await res.blob(), format === 'mp4' ? 'animation.mp4' : 'frames.zip');
    say(`Exported ${format === 'mp4' ? 'animation.mp4' : 'frames.zip'}.`);
  } catch (e) {
    say(`The native server did not answer: ${e.message}`, true);
  } finally {
    updateButtons();
  }
}

async function importSvg(text) {
  say('Importing the drawing (the same rules as animate)...');
  let reply;
  try {
    const res = await fetch('/api/import?gust=0', { method: 'POST', body: text, headers: { 'Content-Type': 'image/svg+xml' } });
    reply = await res.json();
  } catch (e) {
    say(`The native server did not answer: ${e.message}`, true);
    return;
  }
  if (!reply.ok) { say(reply.error, true); return; }
  const error = loadSceneObject({ ...reply.scene }, 'drawing.svg');
  if (!error) {
    state.world.gust = Number($('gust').value) || 0;  // the page's gust (animate's default, 0.3)
    rebuild();
    showSettings();
    const shapes = scene.render?.shapes?.length || 0;
    const notes = reply.notes.join('; ');
    say(`Imported the drawing: ${scene.rods.length} rod(s), ${shapes} shape(s)${notes ? '. ' + (notes.length > 160 ? notes.slice(0, 160) + '...' : notes) : '.'}`);
    statusLine.title = notes;
  }
}

function hookUi() {
  $('play').addEventListener('click', () => setPlaying(!playing));
  $('reset').addEventListener('click', () => { if (loadedOk) { sim.reset(); perf.window = []; draw(); } });
  $('undo').addEventListener('click', undo);
  $('clear').addEventListener('click', () => {
    snapshot();
    const { w, h } = cssSize();
    const world = state.world;
    state = emptyState(w, h);
    state.world = world;
    setPlaying(false);
    rebuild();
  });
  $('save').addEventListener('click', () => {
    download(new Blob([JSON.stringify(scene, null, 2) + '\n'], { type: 'application/json' }), 'scene.json');
  });
  $('load').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (file) loadSceneObject(safeParse(await file.text(), file.name), file.name);
    e.target.value = '';
  });
  $('export-mp4').addEventListener('click', () => exportJob('mp4'));
  $('export-frames').addEventListener('click', () => exportJob('zip'));
  for (const id of ['role', 'model', 'elements', 'clamp', 'stiffness', 'weight', 'damping'])
    $(id).addEventListener('change', onSettingsChange);
  for (const id of ['gravity', 'wind', 'gust']) $(id).addEventListener('change', onWorldChange);
  for (const id of ['comb', 'show-input']) $(id).addEventListener('change', draw);
  $('rod-select').addEventListener('change', () => { selected = $('rod-select').selectedIndex; showSettings(); draw(); });
  window.addEventListener('resize', () => {
    // A fresh page follows the canvas until the first stroke.
    if (!state.base && state.strokes.length === 0) {
      const { w, h } = cssSize();
      const world = state.world;
      state = emptyState(w, h);
      state.world = world;
      scene = buildScene(state);
    }
    draw();
  });
  window.addEventListener('keydown', (e) => {
    if (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT') return;
    if (e.key === ' ') { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === 'r') $('reset').click();
    else if (e.key === 'z' && (e.ctrlKey || e.metaKey)) undo();
  });
  const stage = $('stage');
  stage.addEventListener('dragover', (e) => { e.preventDefault(); stage.classList.add('drop'); });
  stage.addEventListener('dragleave', () => stage.classList.remove('drop'));
  stage.addEventListener('drop', async (e) => {
    e.preventDefault();
    stage.classList.remove('drop');
    const file = e.dataTransfer.files[0];
    if (!file) return;
    const text = await file.text();
    if (/\.svg$/i.test(file.name) || text.trimStart().startsWith('<')) importSvg(text);
    else loadSceneObject(safeParse(text, file.name), file.name);
  });
}

function safeParse(text, name) {
  try { return JSON.parse(text); } catch (e) { say(`${name}: not JSON: ${e.message}`, true); return null; }
}

// ---------------------------------------------------------------- start
function loadScript(src) {
  return new Promise((resolve, reject) => {
    const s = document.createElement('script');
    s.src = src;
    s.onload = resolve;
    s.onerror = () => reject(new Error(src));
    document.head.appendChild(s);
  });
}

async function start() {
  const { w, h } = cssSize();
  state = emptyState(w, h);
  scene = buildScene(state);
  hookUi();
  draw();
  try {
    const res = await fetch('/api/info');
    if (res.ok) serverInfo = { ...(await res.json()), online: true };
  } catch (e) { /* a static server: no native jobs */ }
  try {
    await loadScript('engine/engine.js');
  } catch (e) {
    say('The engine is missing (engine/engine.js): build it with scripts/build (emscripten), or run scripts/studio.', true);
    return;
  }
  M = await createSuperclothoid(); // eslint-disable-line no-undef
  sim = new M.Simulation();
  // The first calls of a WebAssembly function run in the browser's baseline code, before it
  // has optimised them (tens of ms for the fitter, against ~2 ms after): fits of a synthetic
  // stroke at start-up, until one takes under 5 ms (at most 12), make the first stroke drawn
  // as fast as the others.
  const warmStroke = JSON.stringify(Array.from({ length: 60 }, (_, i) => [i * 4, 100 + 30 * Math.sin(i / 8)]));
  const warmOptions = JSON.stringify({ model: 'clothoid', tolerance: FIT_TOLERANCE });
  for (let i = 0; i < 12; ++i) {
    const t0 = performance.now();
    M.fitStroke(warmStroke, warmOptions);
    const ms = performance.now() - t0;
    if (i === 0) warmUpMs = ms;
    warmUpCalls = i + 1;
    if (ms < 5) break;
  }
  showSettings();
  updateButtons();
  requestAnimationFrame(frame);
  say(`Engine ${M.version()} ready: draw a stroke.`);
  window.studio.ready = true;
}

start();
