// Shared pieces of the browser end-to-end tests: start and stop `bolyai serve` on a free port,
// launch Debian's Chromium through playwright-core (from web/'s node_modules; never a downloaded
// browser), open viewer pages, wait for frames, compare pictures, save screenshots.

import { execFile, spawn } from 'node:child_process';
import { createWriteStream, existsSync, mkdirSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { createServer } from 'node:net';
import { dirname, isAbsolute, join, resolve } from 'node:path';
import { setTimeout as sleep } from 'node:timers/promises';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';

export const repoRoot = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const artifactsDir = join(repoRoot, 'build', 'test-artifacts', 'e2e');
mkdirSync(artifactsDir, { recursive: true });

const { chromium } = createRequire(join(repoRoot, 'web', 'package.json'))('playwright-core');

const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-quic',
  '--no-first-run',
  '--disable-component-update',
  '--disable-sync',
];

/** A small viewport keeps CPU ray tracing on a 2-core machine quick. */
export const VIEWPORT = { width: 640, height: 360 };

const SERVER_START_TIMEOUT_MS = 60_000;

/** A port nobody listens on right now (the server binds it a moment later). */
export async function freePort() {
  return new Promise((resolvePort, reject) => {
    const probe = createServer();
    probe.unref();
    probe.on('error', reject);
    probe.listen(0, '127.0.0.1', () => {
      const { port } = probe.address();
      probe.close(() => resolvePort(port));
    });
  });
}

function serverBinary() {
  const binary = process.env.BOLYAI_BINARY || 'build/bolyai';
  return isAbsolute(binary) ? binary : join(repoRoot, binary);
}

const running = new Set();
// However a test file ends, no server outlives it.
process.on('exit', () => {
  for (const child of running) child.kill('SIGKILL');
});

/**
 * Starts `bolyai serve` (or $BOLYAI_BINARY) from the repository root and waits until its HTTP
 * side answers. Output goes to build/test-artifacts/e2e/<logName>.log.
 */
export async function startServer({ port, logName }) {
  const args = ['serve', '--host', '127.0.0.1', '--port', String(port), '--scenes', 'scenes', '--web', 'web/dist'];
  const binary = serverBinary();
  const log = createWriteStream(join(artifactsDir, `${logName}.log`), { flags: 'a' });
  log.write(`\n$ ${binary} ${args.join(' ')}\n`);
  const child = spawn(binary, args, { cwd: repoRoot, stdio: ['ignore', 'pipe', 'pipe'] });
  running.add(child);
  let output = '';
  const collect = (chunk) => {
    output = (output + chunk.toString()).slice(-4000);
    log.write(chunk);
  };
  child.stdout.on('data', collect);
  child.stderr.on('data', collect);
  let exit = null;
  const exited = new Promise((resolveExit) => {
    child.on('error', (error) => {
      exit = `could not start ${binary}: ${error.message}`;
      resolveExit();
    });
    child.on('exit', (code, signal) => {
      running.delete(child);
      exit ??= `exited with ${signal ?? code}`;
      resolveExit();
    });
  });

  const url = `http://127.0.0.1:${port}`;
  const deadline = Date.now() + SERVER_START_TIMEOUT_MS;
  for (;;) {
    if (exit !== null) throw new Error(`server ${exit} before answering on ${url}:\n${output}`);
    try {
      const response = await fetch(`${url}/`, { signal: AbortSignal.timeout(2000) });
      if (response.ok) break;
    } catch {
      // not listening yet
    }
    if (Date.now() > deadline) {
      child.kill('SIGKILL');
      throw new Error(`server did not answer on ${url} within ${SERVER_START_TIMEOUT_MS} ms:\n${output}`);
    }
    await sleep(200);
  }

  return {
    url,
    port,
    output: () => output,
    /** Stops the server (SIGTERM, then SIGKILL after 5 s) and waits until it is gone. */
    async stop() {
      if (exit !== null) return;
      child.kill('SIGTERM');
      const killer = setTimeout(() => child.kill('SIGKILL'), 5000);
      await exited;
      clearTimeout(killer);
      log.end();
    },
  };
}

export async function launchBrowser() {
  return chromium.launch({ executablePath: '/usr/bin/chromium', args: CHROMIUM_ARGS });
}

/**
 * Opens the client in a fresh browser context (so two viewers do not share anything).
 * `contextOptions` go to browser.newContext (hasTouch, permissions, ...); `initScripts` run in
 * the page before its own scripts.
 */
export async function openViewer(browser, serverUrl, query = '', { contextOptions = {}, initScripts = [] } = {}) {
  const context = await browser.newContext({ viewport: VIEWPORT, ...contextOptions });
  for (const script of [installPictureSampler, ...initScripts]) await context.addInitScript(script);
  const page = await context.newPage();
  page.errors = [];
  page.on('pageerror', (error) => page.errors.push(String(error)));
  page.on('console', (message) => {
    if (message.type() === 'error') page.errors.push(message.text());
  });
  await page.goto(`${serverUrl}/${query}`);
  return page;
}

export function debugState(page) {
  return page.evaluate(() => structuredClone(window.__bolyai));
}

/**
 * Waits until `predicate(arg)` (a function run in the page; it reads window.__bolyai) holds,
 * and returns the debug state then.
 */
export async function waitForState(page, predicate, arg, timeout = 30_000) {
  await page.waitForFunction(predicate, arg, { timeout, polling: 50 });
  return debugState(page);
}

export async function waitForFrames(page, atLeast = 1, timeout = 60_000) {
  return waitForState(page, (n) => window.__bolyai.framesDrawn >= n, atLeast, timeout);
}

/**
 * Waits until the picture has settled: the last frame is marked final, or no frame has been
 * drawn for `quietMs` (a server that does not refine sends nothing more for a still view).
 */
export async function waitForStillPicture(page, { quietMs = 1200, timeout = 60_000 } = {}) {
  const deadline = Date.now() + timeout;
  let last = await debugState(page);
  let since = Date.now();
  for (;;) {
    await sleep(100);
    const now = await debugState(page);
    if (now.framesDrawn !== last.framesDrawn) {
      last = now;
      since = Date.now();
    }
    const final = now.lastHeader !== null && (now.lastHeader.flags & 2) !== 0;
    if (now.framesDrawn > 0 && (final || Date.now() - since >= quietMs)) return now;
    if (Date.now() > deadline) throw new Error(`picture did not settle within ${timeout} ms`);
  }
}

/**
 * An init script every viewer page gets: window.__samplePicture(context) reads a 2D context as a
 * grid of RGB samples (every 4th pixel each way), the form pictureDifference compares.
 */
function installPictureSampler() {
  window.__samplePicture = (context) => {
    const { width, height } = context.canvas;
    const data = context.getImageData(0, 0, width, height).data;
    const samples = [];
    for (let y = 0; y < height; y += 4) {
      for (let x = 0; x < width; x += 4) {
        const i = (y * width + x) * 4;
        samples.push(data[i], data[i + 1], data[i + 2]);
      }
    }
    return { width, height, columns: Math.ceil(width / 4), rows: Math.ceil(height / 4), samples };
  };
}

/** The canvas as a grid of RGB samples, read inside the page. */
export async function canvasSamples(page) {
  return page.evaluate(() => window.__samplePicture(document.querySelector('canvas').getContext('2d')));
}

/**
 * The fraction of samples whose largest channel differs by more than `threshold` (JPEG noise
 * stays well below it), over the whole picture or the central `centre` fraction of each side.
 */
export function pictureDifference(a, b, { threshold = 40, centre = 1 } = {}) {
  if (a.width !== b.width || a.height !== b.height) return 1;
  const x0 = Math.floor((a.columns * (1 - centre)) / 2);
  const y0 = Math.floor((a.rows * (1 - centre)) / 2);
  let differing = 0;
  let counted = 0;
  for (let y = y0; y < a.rows - y0; y++) {
    for (let x = x0; x < a.columns - x0; x++) {
      const i = (y * a.columns + x) * 3;
      const delta = Math.max(
        Math.abs(a.samples[i] - b.samples[i]),
        Math.abs(a.samples[i + 1] - b.samples[i + 1]),
        Math.abs(a.samples[i + 2] - b.samples[i + 2]),
      );
      if (delta > threshold) differing++;
      counted++;
    }
  }
  return counted === 0 ? 0 : differing / counted;
}

/**
 * An init script that records every frame the page draws: the canvas sampled, with the scene the
 * page wanted and the room's scene at that moment (the first 60 draws).
 */
export function recordDraws() {
  const original = CanvasRenderingContext2D.prototype.drawImage;
  window.__draws = [];
  CanvasRenderingContext2D.prototype.drawImage = function (...args) {
    original.apply(this, args);
    if (!(args[0] instanceof ImageBitmap) || window.__draws.length >= 60) return;
    window.__draws.push({
      at: performance.now(),
      wanted: window.__bolyai?.wantedScene ?? null,
      roomScene: window.__bolyai?.room?.scene ?? null,
      picture: window.__samplePicture(this),
    });
  };
}

export async function draws(page) {
  return page.evaluate(() => window.__draws);
}

/** The scene file of a catalog id (its stem) under scenes/. */
export function sceneFile(id) {
  for (const folder of ['thesis', 'showcase']) {
    const path = join(repoRoot, 'scenes', folder, `${id}.json`);
    if (existsSync(path)) return path;
  }
  throw new Error(`no scene file for '${id}' under scenes/`);
}

/** `bolyai render` of a scene from its start pose at the viewport's size, as canvas samples read in `page`. */
export async function renderedStart(page, sceneId, { width, height } = VIEWPORT) {
  const out = join(artifactsDir, `render-${sceneId}-${width}x${height}.png`);
  await promisify(execFile)(serverBinary(), ['render', sceneFile(sceneId), '--out', out, '--size', `${width}x${height}`], { cwd: repoRoot });
  const png = readFileSync(out).toString('base64');
  return page.evaluate(async (data) => {
    const image = new Image();
    image.src = `data:image/png;base64,${data}`;
    await image.decode();
    const context = new OffscreenCanvas(image.width, image.height).getContext('2d');
    context.drawImage(image, 0, 0);
    return window.__samplePicture(context);
  }, png);
}

/** Keeps a screenshot of a new part of the page for the README (docs/images/), as well as in the artifacts. */
export async function documentationScreenshot(page, name) {
  const path = await screenshot(page, name);
  const docs = join(repoRoot, 'docs', 'images', `${name}.png`);
  if (process.env.BOLYAI_UPDATE_DOCS_IMAGES === '1') await page.screenshot({ path: docs });
  return path;
}

export async function screenshot(page, name) {
  const path = join(artifactsDir, `${name}.png`);
  await page.screenshot({ path });
  return path;
}

/** Runs `body` with a server and a browser, and always cleans both up. */
export async function withServerAndBrowser(logName, body) {
  const server = await startServer({ port: await freePort(), logName });
  let browser = null;
  try {
    browser = await launchBrowser();
    await body({ server, browser });
  } finally {
    await browser?.close();
    await server.stop();
  }
}

/**
 * withServerAndBrowser for tests that stop the server and start it again on the same port:
 * `stopServer()` and `restartServer()`; whatever runs at the end is stopped.
 */
export async function withRestartingServer(logName, body) {
  const port = await freePort();
  let server = await startServer({ port, logName });
  let browser = null;
  try {
    browser = await launchBrowser();
    await body({
      url: server.url,
      browser,
      stopServer: () => server.stop(),
      async restartServer() {
        server = await startServer({ port, logName });
      },
    });
  } finally {
    await browser?.close();
    await server.stop();
  }
}
