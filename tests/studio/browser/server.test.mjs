// The studio's native server without a browser: the page and engine are served, the SVG
// import gives the scene `animate` writes, the render job returns a real zip and MP4, a bad
// input is one error line, a port in use is exit 2 with one line.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { binary, build, check, failed, root, run, startStudio } from './common.mjs';

const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'studio-server-test-'));
const studio = await startStudio();
const url = studio.url;
try {
  const page = await fetch(url);
  const html = await page.text();
  check(page.ok && html.includes('id="sketch"') && html.includes('id="play"'), 'GET / serves the page');
  for (const asset of ['studio.js', 'scene.js', 'curve.js', 'studio.css']) {
    const res = await fetch(url + asset);
    check(res.ok, `GET /${asset}`, res.headers.get('content-type'));
  }
  const engine = fs.existsSync(path.join(build, 'studio', 'engine', 'engine.wasm'));
  if (engine) {
    const wasm = await fetch(url + 'engine/engine.wasm');
    check(wasm.ok && wasm.headers.get('content-type') === 'application/wasm', 'GET /engine/engine.wasm as application/wasm');
  } else {
    console.log('skip engine files: build/studio/engine/engine.wasm is not built (no emscripten)');
  }
  const info = await (await fetch(url + 'api/info')).json();
  check(typeof info.version === 'string', 'GET /api/info', JSON.stringify(info));

  // The import is animate's assembly: the same scene as `animate -o DIR` writes in DIR/scene.json.
  const svgFile = path.join(root, 'samples', 'drawings', 'flower.svg');
  const imported = await (await fetch(url + 'api/import', { method: 'POST', body: fs.readFileSync(svgFile) })).json();
  check(imported.ok && imported.scene.rods.length > 0, 'POST /api/import flower.svg', `${imported.scene?.rods.length} rods`);
  const animateDir = path.join(tmp, 'animate');
  const animate = await run(binary, ['animate', svgFile, '-o', animateDir, '--no-video', '--duration', '0.01', '-q']);
  if (check(animate.code === 0, 'animate flower.svg (the reference scene)', animate.err.trim())) {
    const written = JSON.parse(fs.readFileSync(path.join(animateDir, 'scene.json'), 'utf8'));
    // --duration changes the written duration only; the rest must be identical.
    written.duration = imported.scene.duration;
    check(JSON.stringify(written) === JSON.stringify(imported.scene), 'the imported scene is the one animate writes');
  }
  const noGust = await (await fetch(url + 'api/import?gust=0', { method: 'POST', body: fs.readFileSync(svgFile) })).json();
  check(noGust.ok && !(noGust.scene.forces || []).some((f) => f.type === 'gust'), 'POST /api/import?gust=0 has no gust');
  const bad = await fetch(url + 'api/import', { method: 'POST', body: '<svg><path d="M 0 0 L"/></svg' });
  const badReply = await bad.json();
  check(bad.status === 400 && !badReply.ok && /^drawing\.svg/.test(badReply.error) && !badReply.error.includes('\n'),
    'a bad SVG is one error line naming drawing.svg', badReply.error);

  // The render job: a short scene, frames as a zip, the video as MP4.
  const scene = {
    duration: 0.2, fps: 30, dt: 0.005, width: 160, height: 120, pixels_per_meter: 400,
    rods: [{ name: 'r', points: [[0.2, 0.05], [0.2, 0.25]], elements: 4,
      material: { EI: 0.001, rhoS: 0.01 }, color: '#2a6f97' }],
  };
  const zip = await fetch(url + 'api/render?format=zip', { method: 'POST', body: JSON.stringify(scene) });
  const zipBytes = Buffer.from(await zip.arrayBuffer());
  const frames = (zipBytes.toString('latin1').match(/frames\/frame_\d+\.png/g) || []).length / 2;  // local + central
  check(zip.ok && zipBytes.readUInt32LE(0) === 0x04034b50 && frames === 7,
    'POST /api/render?format=zip: the 7 frames of 0.2 s at 30 fps', `${frames} frames, ${zipBytes.length} bytes`);
  const unzip = await run('python3', ['-c', 'import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); print(z.testzip() or "ok", len(z.namelist()))', writeTmp('frames.zip', zipBytes)]);
  check(unzip.out.startsWith('ok'), 'the zip reads back (python zipfile, CRCs checked)', unzip.out.trim() || unzip.err.trim());
  if (info.ffmpeg) {
    const mp4 = await fetch(url + 'api/render?format=mp4', { method: 'POST', body: JSON.stringify(scene) });
    const mp4Bytes = Buffer.from(await mp4.arrayBuffer());
    check(mp4.ok && mp4Bytes.toString('latin1', 4, 8) === 'ftyp' &&
      /animation\.mp4/.test(mp4.headers.get('content-disposition') || ''), 'POST /api/render?format=mp4: an MP4 download', `${mp4Bytes.length} bytes`);
  }
  const badScene = await fetch(url + 'api/render?format=zip', { method: 'POST', body: JSON.stringify({ rods: [{ points: [[0, 0], [1, 0]], material: { EI: -1 } }] }) });
  const badSceneReply = await badScene.json();
  check(badScene.status === 400 && /^scene\.json: \$\.rods\[0\]\.material\.EI/.test(badSceneReply.error),
    'a bad scene is the command line\'s error line', badSceneReply.error);

  // A port in use: one line, exit 2.
  const second = await run(binary, ['studio', '--port', String(studio.port)]);
  check(second.code === 2 && second.err.trim().split('\n').length === 1 && /cannot listen/.test(second.err),
    'a port in use: exit 2 and one line', second.err.trim());
} finally {
  const stopped = await studio.stop();
  check(stopped.code === 0, 'SIGTERM stops the server with exit 0', JSON.stringify(stopped));
  fs.rmSync(tmp, { recursive: true, force: true });
}

function writeTmp(name, bytes) {
  const f = path.join(tmp, name);
  fs.writeFileSync(f, bytes);
  return f;
}

if (failed()) { console.log(`${failed()} check(s) failed`); process.exit(1); }
console.log('studio server: all checks passed');
