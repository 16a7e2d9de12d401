// The studio's state and the scene it makes (docs/DESIGN.md 15). The scene is the command
// line's scene format (docs/FORMATS.md, "Scene") and nothing else: what the page simulates,
// saves and sends to the native render job is that one JSON.
import { curveToWorld, sampleCurve } from './curve.js';

// A rod made from a drawn stroke gets `animate`'s defaults for a stroke rod (docs/FORMATS.md,
// "Keys for animate": EI 0.0015, rhoS 0.02, damping 0.01, air 0.02, held at its root, standing
// as drawn by inverse statics) and a bare sketch's settings (duration 4, fps 30, dt 0.005,
// adaptive; a page 0.5 m high).
export const STROKE_DEFAULTS = {
  role: 'rod', model: 'super-clothoid', elements: null, clamp: 'first',
  EI: 0.0015, rhoS: 0.02, damping: 0.01, air: 0.02,
};
export const WORLD_HEIGHT = 0.5;  // m, animate's default page height
export const PALETTE = ['#2a6f97', '#bc4749', '#386641', '#6a4c93', '#e76f51', '#1b998b',
  '#8d6a9f', '#f4a261'];

// Gust forces the page owns carry a comment (allowed in every scene object) so that a loaded
// scene gives its wind and gust back and an edit replaces them, never the scene's own forces.
const WIND_COMMENT = 'studio wind';
const GUST_COMMENT = 'studio gust';

export function emptyState(width, height) {
  return {
    base: null,  // an imported or loaded scene, or null for a fresh page
    page: { width, height, ppm: height / WORLD_HEIGHT },
    strokes: [],  // drawn strokes: {name, input (px), curve (px, fitted), settings, color, width}
    world: { gravity: 9.81, wind: 0, gust: 0.3 },
  };
}

export function freshTemplate(page) {
  return {
    gravity: [0, -9.81], duration: 4, dt: 0.005, adaptive: true, fps: 30,
    pixels_per_meter: page.ppm, width: page.width, height: page.height, rods: [],
  };
}

// A loaded scene as the page's base: its studio-owned gusts give the wind and gust back.
export function stateFromScene(scene, fallbackPage) {
  const base = JSON.parse(JSON.stringify(scene));
  const world = { gravity: 9.81, wind: 0, gust: 0 };
  if (Array.isArray(base.gravity)) world.gravity = -base.gravity[1];
  if (Array.isArray(base.forces)) {
    for (const f of base.forces) {
      const m = typeof f.comment === 'string' && f.comment.match(/^studio (wind|gust) (\S+)$/);
      if (m) world[m[1]] = Number(m[2]);
    }
    base.forces = base.forces.filter((f) => !(typeof f.comment === 'string' && f.comment.startsWith('studio ')));
    if (base.forces.length === 0) delete base.forces;
  }
  const ppm = base.pixels_per_meter || 1000;
  const page = base.width > 0 && base.height > 0
    ? { width: base.width, height: base.height, ppm }
    : { ...fallbackPage, ppm, derived: true };
  return { base, page, strokes: [], world };
}

export function leftEnd(clamp) {
  if (clamp === 'pivot') return { position: 'clamped', angle: 'free' };
  if (clamp === 'free') return { position: 'free', angle: 'free' };
  return { position: 'clamped', angle: 'clamped' };
}

function uniqueName(wanted, taken) {
  let name = wanted, k = 1;
  while (taken.has(name)) name = `${wanted}.${k++}`;
  taken.add(name);
  return name;
}

// The rod entry of a drawn stroke (its fitted curve mapped to the world).
export function strokeRod(stroke, page) {
  const s = stroke.settings;
  const rod = {
    name: stroke.name,
    model: s.model,
    curve: curveToWorld(stroke.curve, page.ppm, page.height),
    material: { EI: s.EI, rhoS: s.rhoS, damping: s.damping, air: s.air },
    rest: s.clamp === 'first' || s.clamp === 'last' ? 'inverse-statics' : 'as-drawn',
    left_end: leftEnd(s.clamp),
    color: stroke.color,
    width: stroke.width,
  };
  if (s.elements) rod.elements = s.elements;
  return rod;
}

// A static stroke: a shape of the drawing (docs/FORMATS.md, "Shapes"), drawn and not simulated.
export function strokeShape(stroke, page) {
  const curve = curveToWorld(stroke.curve, page.ppm, page.height);
  return {
    id: stroke.name,
    paint: { stroke: stroke.color, stroke_width: stroke.width, cap: 'round', join: 'round' },
    paths: [{ points: sampleCurve(curve, 8) }],
  };
}

// The gust of `animate` (pipeline/src/assemble.cpp, addGust): strength x weight per length
// along +x, sin^2 over [0.3, 1.3] s as eight constant windows; the wind is constant.
function gustForces(rod, world) {
  const forces = [];
  const weight = (rod.material?.rhoS ?? 0.01) * 9.81;
  if (world.wind) {
    forces.push({ type: 'gust', rod: rod.name, force: [world.wind * weight, 0],
      comment: `${WIND_COMMENT} ${world.wind}` });
  }
  if (world.gust) {
    const from = 0.3, to = 1.3, windows = 8;
    for (let w = 0; w < windows; ++w) {
      const envelope = Math.sin(Math.PI * (w + 0.5) / windows) ** 2;
      forces.push({ type: 'gust', rod: rod.name, force: [world.gust * envelope * weight, 0],
        from: from + (to - from) * w / windows, to: from + (to - from) * (w + 1) / windows,
        comment: `${GUST_COMMENT} ${world.gust}` });
    }
  }
  return forces;
}

// The scene of the state: the base (or a fresh page's settings), the drawn strokes as rods or
// shapes, gravity, and the page's wind and gust on every rod.
export function buildScene(state) {
  const scene = state.base ? JSON.parse(JSON.stringify(state.base)) : freshTemplate(state.page);
  scene.rods = scene.rods || [];
  scene.gravity = [0, -state.world.gravity];
  const taken = new Set(scene.rods.map((r) => r.name));
  for (const stroke of state.strokes) {
    stroke.name = uniqueName(stroke.wantedName || stroke.name, taken);
    if (stroke.settings.role === 'static') {
      scene.render = scene.render || {};
      scene.render.shapes = scene.render.shapes || [];
      scene.render.shapes.push(strokeShape(stroke, state.page));
    } else {
      scene.rods.push(strokeRod(stroke, state.page));
    }
  }
  const forces = scene.forces || [];
  for (const rod of scene.rods) forces.push(...gustForces(rod, state.world));
  if (forces.length) scene.forces = forces; else delete scene.forces;
  return scene;
}
