// Shared machinery of the SPAT end-to-end tests: start `spat serve --demo` on a temporary
// database and a free port, launch headless Chromium through playwright-core, check pages
// with axe-core, collect console errors, write screenshots.
//
// Environment:
//   SPAT_BIN              the spat binary (default <repo>/target/debug/spat); never built here
//   CHROMIUM              the browser (default /usr/bin/chromium)
//   SPAT_E2E_SCREENSHOTS  folder for screenshots (default <repo>/target/e2e-screenshots)
//   SPAT_E2E_DOCS         when set to a folder, also write the README screenshots there
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const here = path.dirname(fileURLToPath(import.meta.url));
export const repo = path.resolve(here, '..', '..');
const require = createRequire(import.meta.url);
const { chromium } = require('playwright-core');

export const BIN = process.env.SPAT_BIN || path.join(repo, 'target', 'debug', 'spat');
export const CHROME = process.env.CHROMIUM || '/usr/bin/chromium';
export const SHOTS = process.env.SPAT_E2E_SCREENSHOTS || path.join(repo, 'target', 'e2e-screenshots');
export const ADMIN = 'admin-token-for-local-tests';

export function assert(cond, msg) {
  if (!cond) throw new Error('assertion failed: ' + msg);
}
export function assertEq(a, b, msg) {
  const ja = JSON.stringify(a), jb = JSON.stringify(b);
  if (ja !== jb) throw new Error(`assertion failed: ${msg}\n  got:      ${ja}\n  expected: ${jb}`);
}

function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.unref();
    s.on('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

/** Starts the server with the demo; resolves to {base, stop, dir, log}. */
export async function startServer() {
  if (!fs.existsSync(BIN)) throw new Error(`spat binary not found at ${BIN} (build it first or set SPAT_BIN)`);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'spat-e2e-'));
  const port = await freePort();
  const base = `http://127.0.0.1:${port}`;
  const logPath = path.join(dir, 'server.log');
  const log = fs.openSync(logPath, 'w');
  const child = spawn(BIN, ['serve', '--database-url', path.join(dir, 'e2e.db'), '--demo', '--bind', `127.0.0.1:${port}`], {
    env: { ...process.env, SPAT_ADMIN_TOKEN: ADMIN, RUST_LOG: process.env.RUST_LOG || 'warn' },
    stdio: ['ignore', log, log],
  });
  let exited = null;
  child.on('exit', (code, sig) => { exited = { code, sig }; });
  const deadline = Date.now() + 60_000;
  for (;;) {
    if (exited) throw new Error(`server exited early (${JSON.stringify(exited)}):\n${fs.readFileSync(logPath, 'utf8')}`);
    try {
      const r = await fetch(base + '/readyz');
      if (r.ok) {
        const t = await fetch(base + '/api/v1/tasks');
        if (t.ok && (await t.json()).total >= 4) break;
      }
    } catch (_) { /* not up yet */ }
    if (Date.now() > deadline) throw new Error('server did not become ready in 60 s:\n' + fs.readFileSync(logPath, 'utf8'));
    await new Promise((r) => setTimeout(r, 150));
  }
  const stop = async () => {
    if (!exited) {
      child.kill('SIGTERM');
      await new Promise((r) => { const t = setTimeout(() => { child.kill('SIGKILL'); r(); }, 5000); child.on('exit', () => { clearTimeout(t); r(); }); });
    }
    fs.closeSync(log);
    fs.rmSync(dir, { recursive: true, force: true });
  };
  return { base, stop, dir, logPath };
}

/** JSON over HTTP against the server (Node's fetch). */
export async function http(base, p, { method = 'GET', token, body } = {}) {
  const headers = { Accept: 'application/json' };
  if (token) headers.Authorization = 'Bearer ' + token;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  let r;
  for (let attempt = 1; ; attempt++) {
    try {
      r = await fetch(base + p, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
      break;
    } catch (e) {
      // A kept-alive connection the server closed at the same moment (undici's "fetch
      // failed" / "other side closed"): retry reads; writes only when nothing was sent.
      const cause = e && e.cause ? `${e.cause.code || ''} ${e.cause.message || e.cause}` : '';
      if (attempt >= 3 || (method !== 'GET' && !/ECONNREFUSED|ECONNRESET|other side closed/.test(cause))) {
        throw new Error(`${method} ${p}: ${e.message} ${cause}`);
      }
      await new Promise((res) => setTimeout(res, 100 * attempt));
    }
  }
  const text = await r.text();
  let data = null;
  try { data = text ? JSON.parse(text) : null; } catch (_) { data = text; }
  return { status: r.status, data };
}

export async function launch() {
  if (!fs.existsSync(CHROME)) throw new Error(`chromium not found at ${CHROME} (apt-get install -y chromium, or set CHROMIUM)`);
  // playwright's launch() always gives Chromium a fresh temporary --user-data-dir (and
  // refuses one in args), so every run starts with an empty profile.
  const browser = await chromium.launch({
    executablePath: CHROME,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--no-first-run', '--disable-quic', '--disable-sync', '--disable-dev-shm-usage'],
  });
  const close = async () => {
    await browser.close();
  };
  return { browser, close };
}

/** Records console errors and uncaught exceptions of a page; `allow` filters known ones. */
export function watchConsole(page) {
  const errors = [];
  const state = { allow: [] };
  page.on('console', (m) => {
    const text = `${m.text()} (${(m.location() && m.location().url) || page.url()})`;
    if (m.type() === 'error' && !state.allow.some((re) => re.test(text))) errors.push('console: ' + text);
  });
  page.on('pageerror', (e) => errors.push('pageerror: ' + e.message));
  return {
    errors,
    allow(re) { state.allow.push(re); },
    clearAllow() { state.allow = []; },
    check(what) { assert(errors.length === 0, `no console errors on ${what}, got:\n  ${errors.join('\n  ')}`); },
  };
}

const AXE_SOURCE = fs.readFileSync(require.resolve('axe-core/axe.min.js'), 'utf8');

/** Runs axe-core on the page; throws on serious or critical violations. */
export async function checkA11y(page, what) {
  // Evaluated over CDP, which the pages' Content-Security-Policy (script-src 'self') does
  // not apply to, so the policy stays on while axe runs.
  if (!(await page.evaluate(() => typeof window.axe !== 'undefined'))) await page.evaluate(AXE_SOURCE);
  const result = await page.evaluate(async () => {
    // eslint-disable-next-line no-undef
    // target-size (WCAG 2.2, 2.5.8: targets of at least 24 × 24 px) is off by default.
    const r = await axe.run(document, { resultTypes: ['violations'], rules: { 'target-size': { enabled: true } } });
    return r.violations.map((v) => ({ id: v.id, impact: v.impact, help: v.help, nodes: v.nodes.slice(0, 3).map((n) => n.target.join(' ')) }));
  });
  const bad = result.filter((v) => v.impact === 'serious' || v.impact === 'critical');
  const minor = result.filter((v) => !bad.includes(v));
  if (minor.length) console.log(`  axe (${what}): minor/moderate: ${minor.map((v) => v.id).join(', ')}`);
  assert(bad.length === 0, `no serious accessibility violations on ${what}, got:\n${JSON.stringify(bad, null, 2)}`);
}

/** Every visible link, button, field and summary is at least 24 × 24 CSS px (WCAG 2.2,
 *  2.5.8), inline links in running text included. */
export async function checkTargets(page, what) {
  const small = await page.evaluate(() => {
    const out = [];
    for (const e of document.querySelectorAll('a[href], button, select, input:not([type="hidden"]), summary, textarea')) {
      if (e.closest('.visually-hidden, [hidden]')) continue;
      const cs = getComputedStyle(e);
      if (cs.display === 'none' || cs.visibility === 'hidden') continue;
      for (const r of e.getClientRects()) {
        if (r.width === 0 && r.height === 0) continue;
        if (r.height < 24 - 0.01 || r.width < 24 - 0.01) out.push(`${e.tagName.toLowerCase()}${e.id ? '#' + e.id : ''} "${(e.textContent || e.value || '').trim().slice(0, 30)}" ${r.width.toFixed(1)}×${r.height.toFixed(1)}`);
      }
    }
    return out;
  });
  assert(small.length === 0, `every target on ${what} is at least 24 × 24 px, too small:\n  ${small.join('\n  ')}`);
}

export async function shot(page, name, opts = {}) {
  fs.mkdirSync(SHOTS, { recursive: true });
  const file = path.join(SHOTS, name + '.png');
  await page.screenshot({ path: file, fullPage: !!opts.fullPage });
  if (process.env.SPAT_E2E_DOCS && opts.docs) {
    fs.mkdirSync(process.env.SPAT_E2E_DOCS, { recursive: true });
    // README pictures: the visible viewport only, so they stay small.
    await page.screenshot({ path: path.join(process.env.SPAT_E2E_DOCS, opts.docs) });
  }
  return file;
}

/** Screenshot of one element, to the screenshot folder (and to the README folder). */
export async function shotOf(page, selector, name, docs) {
  fs.mkdirSync(SHOTS, { recursive: true });
  const loc = page.locator(selector).first();
  await loc.screenshot({ path: path.join(SHOTS, name + '.png') });
  if (process.env.SPAT_E2E_DOCS && docs) await loc.screenshot({ path: path.join(process.env.SPAT_E2E_DOCS, docs) });
}

export async function taskByName(base, name) {
  const { data } = await http(base, '/api/v1/tasks?limit=500');
  const t = data.items.find((x) => x.name === name);
  assert(t, `task ${name} exists in the demo`);
  return t;
}

/** An operator's tab: the admin token is already in this context's sessionStorage, as if
 *  typed into the token box once (environment data is private without a token). */
export async function asAdmin(context) {
  await context.addInitScript((token) => {
    try { sessionStorage.setItem('spat.admin.token', token); } catch (_) { /* opaque origin */ }
  }, ADMIN);
  return context;
}

/** Waits until a dashboard page has loaded and its live streams are open. A live page
 *  never reaches Playwright's 'networkidle' (its SSE streams stay open), so this waits for
 *  the pages' own signal instead, then lets the last fetches finish. */
export async function settled(page) {
  await page.waitForFunction(() => {
    const badges = [...document.querySelectorAll('.live-state')];
    const dash = document.getElementById('live');
    const fatal = document.getElementById('fatal');
    return (fatal && !fatal.hidden)
      || (badges.length > 0 && badges.every((b) => b.dataset.state === 'live' || b.dataset.state === 'refused'))
      || (dash && !document.querySelector('.live-state') && /^Live/.test(dash.textContent));
  }, null, { timeout: 30_000 });
  await page.waitForTimeout(500);
}
