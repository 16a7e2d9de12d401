// Shared by the studio's tests: start `superclothoid studio --port 0` and read its URL.
import { spawn } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const here = path.dirname(fileURLToPath(import.meta.url));
export const root = path.resolve(here, '../../..');
export const build = process.env.SUPERCLOTHOID_BUILD_DIR || path.join(root, 'build');
export const binary = process.env.SUPERCLOTHOID_BINARY || path.join(build, 'apps', 'superclothoid');

let failures = 0;
export function check(ok, what, detail = '') {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${detail ? ': ' + detail : ''}`);
  if (!ok) failures += 1;
  return ok;
}
export function failed() { return failures; }

// The server on a free port; resolves {url, proc, stop()} once it printed its URL.
export function startStudio(args = []) {
  return new Promise((resolve, reject) => {
    const proc = spawn(binary, ['studio', '--port', '0', ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    const timer = setTimeout(() => { proc.kill('SIGTERM'); reject(new Error(`studio did not start: ${err}`)); }, 20000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/studio: (http:\/\/\S+)/);
      if (m) {
        clearTimeout(timer);
        const stop = () => new Promise((done) => { proc.once('exit', (code, signal) => done({ code, signal })); proc.kill('SIGTERM'); });
        resolve({ url: m[1], port: Number(new URL(m[1]).port), proc, stop, stderr: () => err });
      }
    });
    proc.stderr.on('data', (d) => { err += d; });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`studio exited ${code}: ${err}`)); });
  });
}

export function run(cmd, args) {
  return new Promise((resolve) => {
    const proc = spawn(cmd, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    proc.stdout.on('data', (d) => { out += d; });
    proc.stderr.on('data', (d) => { err += d; });
    proc.on('exit', (code) => resolve({ code, out, err }));
  });
}
