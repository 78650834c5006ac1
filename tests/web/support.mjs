// Shared parts of the dashboard tests: a real `mcbench serve` on a free 127.0.0.1 port with a
// temp SQLite file, a real HTTP client (fetch), the npm packages from web/node_modules, and the
// build directory's paths. ctest sets MCB_BINARY_DIR and MCB_SOURCE_DIR (tests/web.cmake).
import {spawn} from 'node:child_process';
import {createRequire} from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export const binaryDir = process.env.MCB_BINARY_DIR;
export const sourceDir = process.env.MCB_SOURCE_DIR;
if (!binaryDir || !sourceDir) throw new Error('set MCB_BINARY_DIR and MCB_SOURCE_DIR (ctest does)');
export const mcbench = path.join(binaryDir, 'mcbench');

// web/node_modules, where scripts/install-deps.sh put the pinned packages.
export const requireWeb = createRequire(path.join(sourceDir, 'web', 'package.json'));

export function tempDir(prefix) {
  return fs.mkdtempSync(path.join(os.tmpdir(), prefix));
}

// The bundled example `name` (scenarios/jobs/NAME.json) as an object.
export function example(name) {
  return JSON.parse(fs.readFileSync(path.join(sourceDir, 'scenarios', 'jobs', `${name}.json`), 'utf8'));
}

// fetch, sent once more on a new connection when a GET's kept-alive connection was closed by
// the service (--keep-alive-timeout) while this process was busy rendering, or when the service
// stopped sending a response this process did not read within its send deadline, as a browser
// does. Anything else, and any other method, fails as it came.
export async function fetchAgainOnClosed(url, init = {}) {
  try {
    return await fetch(url, init);
  } catch (err) {
    if ((init.method ?? 'GET') !== 'GET' || err.cause?.code !== 'UND_ERR_SOCKET') throw err;
    return fetch(url, init);
  }
}

// Starts `mcbench serve --port 0 --db <temp>/jobs.db ...extra`; resolves once it listens.
export async function startServer(extra = []) {
  const dir = tempDir('mcb-web-');
  const stderrPath = path.join(dir, 'serve.log');
  const err = fs.openSync(stderrPath, 'a');
  const proc = spawn(mcbench, ['serve', '--host', '127.0.0.1', '--port', '0',
                               '--db', path.join(dir, 'jobs.db'), ...extra],
                     {stdio: ['ignore', 'pipe', err]});
  const url = await new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error(`mcbench serve did not start; see ${stderrPath}`)), 60000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/listening on (http:\/\/[\d.]+:\d+)/);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    proc.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`mcbench serve exited with ${code}: ${fs.readFileSync(stderrPath, 'utf8')}`));
    });
  });
  proc.stdout.resume();
  const token = extra.includes('--token') ? extra[extra.indexOf('--token') + 1] : null;
  return {
    url, dir, proc, stderrPath,
    // The /v1 API over real HTTP; throws on a non-2xx answer with its body.
    async api(p, {method = 'GET', body} = {}) {
      const headers = {};
      if (token) headers.Authorization = `Bearer ${token}`;
      if (body !== undefined) headers['Content-Type'] = 'application/json';
      const send = async () => {
        const r = await fetchAgainOnClosed(url + p, {method, headers,
                                                     body: body === undefined || typeof body === 'string' ? body : JSON.stringify(body)});
        return [r, await r.text()];
      };
      let res, text;
      try {
        [res, text] = await send();
      } catch (err) {
        // The body's read can fail the same way as the request (the connection closed while
        // the response was coming): a GET is sent again.
        if (method !== 'GET' || err.cause?.code !== 'UND_ERR_SOCKET') throw err;
        [res, text] = await send();
      }
      if (!res.ok) throw Object.assign(new Error(`${method} ${p}: ${res.status} ${text}`), {status: res.status, text});
      return text ? JSON.parse(text) : null;
    },
    // Polls the job until it has finished; returns its last view.
    async waitFinished(id, timeoutMs = 180000) {
      const end = Date.now() + timeoutMs;
      for (;;) {
        const job = await this.api(`/v1/jobs/${id}`);
        if (!['queued', 'running'].includes(job.status)) return job;
        if (Date.now() > end) throw new Error(`job ${id} still ${job.status} after ${timeoutMs} ms`);
        await new Promise((r) => setTimeout(r, 250));
      }
    },
    async stop() {
      if (proc.exitCode === null) {
        const exited = new Promise((r) => proc.once('exit', r));
        proc.kill('SIGTERM');
        await exited;
      }
      fs.closeSync(err);
    },
  };
}

// Headless Debian chromium through playwright-core.
export async function launchChromium() {
  const {chromium} = requireWeb('playwright-core');
  return chromium.launch({executablePath: '/usr/bin/chromium', args: ['--no-sandbox']});
}

// The directory screenshots go to (under the build directory, kept after the test).
export function screenshotDir() {
  const dir = path.join(binaryDir, 'web-screenshots');
  fs.mkdirSync(dir, {recursive: true});
  return dir;
}

// Counts the items of every scenegraph mark named `name` in a vega View (the counted data
// marks of a plot, the layer the server names "primary"; see docs/dashboard-contract.md).
export function countSceneMarks(view, name = 'primary_marks') {
  let n = 0;
  (function walk(node) {
    if (!node) return;
    if (node.marktype && node.name === name) n += (node.items || []).length;
    for (const item of node.items || []) walk(item);
  })(view.scenegraph().root);
  return n;
}
