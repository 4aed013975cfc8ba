// Opens a motionvocab report in headless Chromium through the DevTools protocol (no npm
// packages: Node's WebSocket, run with --experimental-websocket) and prints what it saw as
// JSON, for tests/integration/report_browser_test.cpp to judge:
//   errors      every console error, uncaught exception and failed load, on either page
//   index       session links, table rows, whether a run or "no run recorded" is shown
//   session     plots (id, drawn size, element count), player state before/after waiting,
//               frame counter while paused, non-background fraction of the player's canvas,
//               and the result of switching to a sample and a synthesised stream
// Screenshots of both pages (and of the player) are written to the given directory.
// Usage: node --experimental-websocket check_report.mjs CHROMIUM INDEX.html SESSION.html OUT_DIR
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const [chromiumPath, indexPath, sessionPath, outDir] = process.argv.slice(2);
if (!outDir) {
  process.stderr.write('usage: check_report.mjs CHROMIUM INDEX.html SESSION.html OUT_DIR\n');
  process.exit(2);
}
const profile = mkdtempSync(join(tmpdir(), 'mv-report-chromium-'));
const chromium = spawn(chromiumPath, [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--no-first-run', '--no-default-browser-check', `--user-data-dir=${profile}`,
  '--remote-debugging-port=0', '--window-size=1280,900', 'about:blank'], { stdio: ['ignore', 'ignore', 'pipe'] });

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
function finish(code, result) {
  chromium.kill('SIGKILL');
  try { rmSync(profile, { recursive: true, force: true }); } catch { /* best effort */ }
  if (result) process.stdout.write(JSON.stringify(result) + '\n');
  process.exit(code);
}
const watchdog = setTimeout(() => { process.stderr.write('check_report: timed out\n'); finish(3); }, 120000);

const endpoint = await new Promise((resolve, reject) => {
  let text = '';
  chromium.stderr.on('data', (chunk) => {
    text += chunk.toString();
    const match = text.match(/DevTools listening on (ws:\/\/\S+)/);
    if (match) resolve(match[1]);
  });
  chromium.on('exit', (code) => reject(new Error(`chromium exited (${code}): ${text.slice(-2000)}`)));
}).catch((e) => { process.stderr.write(`check_report: ${e.message}\n`); finish(3); });

const socket = new WebSocket(endpoint);
await new Promise((resolve, reject) => { socket.onopen = resolve; socket.onerror = reject; });
let nextId = 1;
const pending = new Map();
const listeners = [];
socket.onmessage = (event) => {
  const message = JSON.parse(event.data);
  if (message.id && pending.has(message.id)) {
    const { resolve, reject } = pending.get(message.id);
    pending.delete(message.id);
    if (message.error) reject(new Error(`${message.error.message} (${message.error.code})`)); else resolve(message.result);
  } else if (message.method) {
    for (const listener of listeners) listener(message);
  }
};
function send(method, params = {}, sessionId = undefined) {
  const id = nextId++;
  socket.send(JSON.stringify({ id, method, params, sessionId }));
  return new Promise((resolve, reject) => pending.set(id, { resolve, reject }));
}

const errors = [];
listeners.push((m) => {
  if (m.method === 'Runtime.consoleAPICalled' && (m.params.type === 'error' || m.params.type === 'assert')) {
    errors.push('console: ' + m.params.args.map((a) => a.value ?? a.description ?? '').join(' '));
  } else if (m.method === 'Runtime.exceptionThrown') {
    const d = m.params.exceptionDetails;
    errors.push(`exception: ${d.exception?.description ?? d.text} at ${d.url ?? ''}:${d.lineNumber}`);
  } else if (m.method === 'Log.entryAdded' && m.params.entry.level === 'error') {
    errors.push(`log: ${m.params.entry.text} ${m.params.entry.url ?? ''}`);
  }
});

const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
const page = (method, params) => send(method, params, sessionId);
await page('Runtime.enable');
await page('Log.enable');
await page('Page.enable');
await page('Emulation.setDeviceMetricsOverride', { width: 1280, height: 900, deviceScaleFactor: 1, mobile: false });

async function open(path) {
  const loaded = new Promise((resolve) => listeners.push((m) => { if (m.method === 'Page.loadEventFired') resolve(); }));
  await page('Page.navigate', { url: pathToFileURL(path).href });
  await loaded;
}
async function evaluate(expression) {
  const r = await page('Runtime.evaluate', { expression, returnByValue: true, awaitPromise: true });
  if (r.exceptionDetails) throw new Error(`evaluate failed: ${r.exceptionDetails.exception?.description ?? r.exceptionDetails.text}`);
  return r.result.value;
}
async function screenshot(file, clip) {
  const shot = await page('Page.captureScreenshot', { format: 'png', captureBeyondViewport: true, clip: { ...clip, scale: 1 } });
  writeFileSync(join(outDir, file), Buffer.from(shot.data, 'base64'));
}
async function waitFor(expression, ms) {
  for (let waited = 0; waited < ms; waited += 100) {
    if (await evaluate(expression)) return true;
    await sleep(100);
  }
  return false;
}
async function fullPageClip(maxHeight) {
  const height = await evaluate('document.documentElement.scrollHeight');
  return { x: 0, y: 0, width: 1280, height: Math.min(height, maxHeight) };
}

const result = { errors };
try {
  await open(indexPath);
  result.index = await evaluate(`({
    sessionLinks: [...document.querySelectorAll('#session-table a')].map((a) => a.getAttribute('href')),
    rows: document.querySelectorAll('#session-table tbody tr').length,
    noRun: !!document.getElementById('no-run'),
    provenance: !!document.querySelector('#provenance table'),
  })`);
  await screenshot('index.png', await fullPageClip(1600));

  await open(sessionPath);
  const plotsExpression = `[...document.querySelectorAll('svg.plot')].map((svg) => {
      const box = svg.getBoundingClientRect();
      return { id: svg.id, width: box.width, height: box.height, elements: svg.querySelectorAll('*').length,
               marks: svg.querySelectorAll('rect, circle, polyline, path, line').length };
    })`;
  result.session = { plots: await evaluate(plotsExpression) };
  const s = result.session;
  s.playerPresent = await evaluate(`!!document.getElementById('player-view')`);
  s.ready = await waitFor('window.MV_PLAYER_STATE && window.MV_PLAYER_STATE.ready', 20000);
  s.first = await evaluate('({...window.MV_PLAYER_STATE, counter: document.getElementById("frame-counter").dataset.frame})');
  // A loaded runner may skip animation frames for a while: wait for a change, not a fixed time.
  await waitFor(`window.MV_PLAYER_STATE.frame !== ${s.first.frame}`, 10000);
  s.second = await evaluate('({...window.MV_PLAYER_STATE, counter: document.getElementById("frame-counter").dataset.frame})');
  // The canvas must show the figure: count pixels far from the background colour.
  s.canvas = await evaluate(`(() => {
    const source = document.querySelector('#player-view canvas');
    if (!source) return null;
    const c = document.createElement('canvas');
    c.width = 160; c.height = 120;
    const g = c.getContext('2d');
    g.drawImage(source, 0, 0, c.width, c.height);
    const data = g.getImageData(0, 0, c.width, c.height).data;
    let figure = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (Math.abs(data[i] - 238) + Math.abs(data[i + 1] - 240) + Math.abs(data[i + 2] - 245) > 60) ++figure;
    }
    return { width: source.width, height: source.height, figureFraction: figure / (c.width * c.height) };
  })()`);
  // Pause: the counter must stop; play again: it must move.
  await evaluate(`document.getElementById('player-play').click()`);
  await sleep(300);
  const pausedAt = await evaluate('window.MV_PLAYER_STATE.frame');
  await sleep(800);
  s.paused = { at: pausedAt, after: await evaluate('window.MV_PLAYER_STATE.frame'),
               button: await evaluate(`document.getElementById('player-play').textContent`) };
  await evaluate(`document.getElementById('player-play').click()`);
  await screenshot('player.png', await evaluate(`(() => { const r = document.getElementById('player').getBoundingClientRect();
    return { x: r.left + window.scrollX, y: r.top + window.scrollY, width: r.width, height: r.height }; })()`));
  await screenshot('session.png', await fullPageClip(3200));
  // Every kind of source loads and plays.
  s.kinds = {};
  for (const kind of ['sample', 'synth']) {
    const index = await evaluate(`window.MV_PLAYER.sources.findIndex((x) => x.kind === '${kind}')`);
    if (index < 0) { s.kinds[kind] = null; continue; }
    const before = await evaluate('window.MV_PLAYER_STATE.loaded');
    await evaluate(`(() => { const sel = document.getElementById('player-source'); sel.value = '${index}';
      sel.dispatchEvent(new Event('change')); })()`);
    const ready = await waitFor(`window.MV_PLAYER_STATE.loaded > ${before} && window.MV_PLAYER_STATE.ready`, 20000);
    const a = await evaluate('window.MV_PLAYER_STATE.frame');
    await waitFor(`window.MV_PLAYER_STATE.frame !== ${a}`, 10000);
    const b = await evaluate('window.MV_PLAYER_STATE');
    s.kinds[kind] = { ready, label: await evaluate(`window.MV_PLAYER.sources[${index}].label`), frames: b.frames,
                      first: a, second: b.frame, source: b.source, index };
  }
  await sleep(200);
  clearTimeout(watchdog);
  finish(0, result);
} catch (e) {
  result.failure = e.message;
  clearTimeout(watchdog);
  finish(1, result);
}
