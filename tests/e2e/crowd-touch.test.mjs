// The crowd page as a crowd worker meets it, on a 390 × 844 touch phone and on a 1366 × 900
// desktop (thesis §5.3.1): at "Fit" no two map labels overlap and none is cut off; a tap
// (phone) or a double click (desktop) zooms in with the tapped point brought to the centre,
// and the dining table is then at least 44 px in its smaller dimension; a pinch keeps the
// point between the fingers under them. An item dragged from the tray turns the surface
// under the finger (or mouse) green — the `allowed` state — and is put where it is
// released; press and hold on the map carries a chosen item; a two-finger twist turns it.
// The help text follows the input in use. The completion code stays on one line and copies.
// Through the API, every placement is stored exactly as placed. axe-core and the 24 px
// target check run at every step; screenshots of every step go to the screenshot folder.
import { startServer, launch, http, watchConsole, checkA11y, checkTargets, shot, assert, assertEq } from './lib.mjs';

const SURFACE = 'Dining Table';
const near = (a, b, eps, msg) => assert(Math.abs(a - b) <= eps, `${msg}: ${a} ≈ ${b} (±${eps})`);
const wrap = (a) => Math.atan2(Math.sin(a), Math.cos(a));

function compose(a, b) {
  const c = Math.cos(a.theta), s = Math.sin(a.theta);
  return { x: a.x + c * b.x - s * b.y, y: a.y + s * b.x + c * b.y, theta: a.theta + b.theta };
}
function relative(a, b) {
  const c = Math.cos(a.theta), s = Math.sin(a.theta), dx = b.x - a.x, dy = b.y - a.y;
  return { x: c * dx + s * dy, y: -s * dx + c * dy, theta: b.theta - a.theta };
}
function surfaceWorld(layout, name) {
  for (const r of layout.rooms) for (const s of r.surface) if (s.name === name) return { pose: compose(r.position, s.position), footprint: s.footprint };
  throw new Error('no surface ' + name);
}

/** Screen point of a world point, and world point of a screen point, on the map. */
const toScreen = (page, w) => page.evaluate(({ x, y }) => {
  const svg = document.getElementById('map');
  const p = svg.createSVGPoint();
  p.x = x; p.y = -y;
  const q = p.matrixTransform(svg.getScreenCTM());
  return { x: q.x, y: q.y };
}, w);
const toWorld = (page, s) => page.evaluate(({ x, y }) => {
  const svg = document.getElementById('map');
  const p = svg.createSVGPoint();
  p.x = x; p.y = y;
  const q = p.matrixTransform(svg.getScreenCTM().inverse());
  return { x: q.x, y: -q.y };
}, s);
const onSurface = async (page, layout, surface, local) => toScreen(page, compose(surfaceWorld(layout, surface).pose, { x: local.x, y: local.y, theta: 0 }));

/** The map's labels as laid out: no two visible ones overlap, none leaves the map or goes
 *  under its tools. Returns {visible, hidden, names}. */
async function checkLabels(page, what) {
  const r = await page.evaluate(() => {
    const svg = document.getElementById('map');
    const box = svg.getBoundingClientRect();
    const tools = document.querySelector('.map-tools').getBoundingClientRect();
    const shown = [], hidden = [];
    for (const t of svg.querySelectorAll('text')) {
      const cs = getComputedStyle(t);
      if (cs.display === 'none') continue;
      if (cs.visibility === 'hidden') { hidden.push(t.textContent); continue; }
      const b = t.getBoundingClientRect();
      shown.push({ name: t.textContent, left: b.left, right: b.right, top: b.top, bottom: b.bottom });
    }
    return { box: { left: box.left, right: box.right, top: box.top, bottom: box.bottom }, tools: { left: tools.left, right: tools.right, top: tools.top, bottom: tools.bottom }, shown, hidden };
  });
  const ov = (a, b) => Math.max(0, Math.min(a.right, b.right) - Math.max(a.left, b.left)) * Math.max(0, Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top));
  const bad = [];
  for (let i = 0; i < r.shown.length; i++) {
    const a = r.shown[i];
    if (a.left < r.box.left - 0.5 || a.right > r.box.right + 0.5 || a.top < r.box.top - 0.5 || a.bottom > r.box.bottom + 0.5) bad.push(`${a.name} is cut off by the map's edge`);
    if (ov(a, r.tools) > 0.5) bad.push(`${a.name} is under the map tools`);
    for (let j = i + 1; j < r.shown.length; j++) if (ov(a, r.shown[j]) > 0.5) bad.push(`${a.name} overlaps ${r.shown[j].name}`);
  }
  assert(bad.length === 0, `labels on ${what}:\n  ${bad.join('\n  ')}`);
  return { visible: r.shown.length, hidden: r.hidden.length, names: r.shown.map((x) => x.name) };
}

async function tableBox(page) {
  return page.locator(`polygon[data-surface="${SURFACE}"]`).boundingBox();
}

async function mapCentre(page) {
  const b = await page.locator('#map').boundingBox();
  return { x: b.x + b.width / 2, y: b.y + b.height / 2 };
}

async function helpShown(page) {
  return page.evaluate(() => [...document.querySelectorAll('[data-for-input]')].filter((e) => !e.hidden).map((e) => e.dataset.forInput));
}

const VIEWPORTS = [
  { name: 'phone', viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true },
  { name: 'desktop', viewport: { width: 1366, height: 900 }, hasTouch: false, isMobile: false },
];

export default async function crowdTouch() {
  const server = await startServer();
  const { browser, close } = await launch();
  try {
    for (const vp of VIEWPORTS) await run(browser, server, vp);
  } finally {
    await close();
    await server.stop();
  }
}

async function run(browser, server, vp) {
  const phone = vp.name === 'phone';
  const context = await browser.newContext({ viewport: vp.viewport, deviceScaleFactor: 1, hasTouch: vp.hasTouch, isMobile: vp.isMobile });
  await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: server.base });
  const page = await context.newPage();
  const con = watchConsole(page);
  const cdp = await context.newCDPSession(page);
  const touch = (type, pts) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: pts.map(([x, y], id) => ({ x, y, id })) });
  // A phone user taps the buttons; a desktop user clicks them.
  const press = (sel) => (phone ? page.tap(sel) : page.click(sel));
  const step = async (what, name) => {
    await checkA11y(page, `crowd ${vp.name}: ${what}`);
    await checkTargets(page, `crowd ${vp.name}: ${what}`);
    await shot(page, `crowd-${vp.name}-${name}`, { docs: `crowd-${vp.name}-${name}.png` });
  };

  // 0. Every configuration of the world at Fit: the session the server starts is shown
  // with each configuration in turn (the answer rewritten in the browser), and the labels
  // are checked for overlaps and clipping.
  const table = (await http(server.base, '/api/v1/tasks?limit=500')).data.items.find((t) => t.name === 'table');
  const configs = (await http(server.base, `/api/v1/worlds/${table.world_id}/configurations`)).data;
  const cfgList = Array.isArray(configs) ? configs : configs.items;
  let minShown = Infinity, hiddenTotal = 0;
  for (const cfg of cfgList) {
    await page.route('**/api/v1/tasks/*/sessions', async (route) => {
      const res = await route.fetch();
      const body = await res.json();
      body.configuration = cfg;
      await route.fulfill({ response: res, json: body });
    });
    await page.goto(server.base + '/crowd?task=table');
    await page.waitForSelector('#session:not([hidden]) polygon[data-surface]');
    const r = await checkLabels(page, `${vp.name} at Fit in ${cfg.name}`);
    minShown = Math.min(minShown, r.visible);
    hiddenTotal += r.hidden;
    assert(r.visible >= r.hidden, `${vp.name} ${cfg.name}: at least half the labels are shown at Fit (${r.visible} shown, ${r.hidden} hidden)`);
    await page.unroute('**/api/v1/tasks/*/sessions');
    await page.evaluate(() => localStorage.clear());
  }
  console.log(`  ${vp.name}: ${cfgList.length} configurations at Fit, no label overlaps or clipping; at least ${minShown} labels shown in each, ${hiddenTotal} hidden in all`);

  await page.goto(server.base + '/crowd?task=table');
  await page.waitForSelector('#session:not([hidden]) polygon[data-surface]');
  await page.waitForSelector('.item-btn');
  const saved = await page.evaluate(() => JSON.parse(localStorage.getItem(Object.keys(localStorage).find((k) => k.startsWith('spat.crowd.task.')))));
  const layout = (await http(server.base, `/api/v1/sessions/${saved.sessionId}`, { token: saved.token })).data.configuration.layout;
  const allLabels = await page.locator('#map text').count();

  // 1. At Fit: labels laid out without collisions, none clipped.
  await press('#zoom-fit');
  const fit = await checkLabels(page, `${vp.name} at Fit`);
  console.log(`  ${vp.name} at Fit: ${fit.visible} labels shown, ${fit.hidden} hidden until zoom`);
  assert(fit.visible >= (phone ? 8 : 12), `${vp.name}: most labels are shown at Fit (${fit.visible}: ${fit.names.join(', ')})`);
  assert(fit.names.includes(SURFACE), `${vp.name}: the dining table is named at Fit`);
  assert(allLabels > fit.visible || !phone, 'some labels wait for a zoom on the phone');
  await step('at Fit', '1-fit');

  // 2. One zoom on the table: the tapped (double-clicked) point comes to the centre and the
  // table is at least 44 px in its smaller dimension.
  const t0 = await tableBox(page);
  const p0 = { x: t0.x + t0.width * 0.3, y: t0.y + t0.height * 0.6 };
  const w0 = await toWorld(page, p0);
  if (phone) await page.touchscreen.tap(p0.x, p0.y);
  else await page.mouse.dblclick(p0.x, p0.y);
  const c = await mapCentre(page);
  const p1 = await toScreen(page, w0);
  near(p1.x, c.x, 3, `${vp.name}: the zoomed point is at the centre (x)`);
  near(p1.y, c.y, 3, `${vp.name}: the zoomed point is at the centre (y)`);
  const t1 = await tableBox(page);
  assert(Math.min(t1.width, t1.height) >= 44, `${vp.name}: after one zoom the table is ≥ 44 px (${t1.width.toFixed(0)} × ${t1.height.toFixed(0)}, at Fit ${t0.width.toFixed(0)} × ${t0.height.toFixed(0)})`);
  await checkLabels(page, `${vp.name} after one zoom`);
  await step('after one zoom', '2-zoomed');

  // 3. Pinch (phone): the world point under the fingers' midpoint stays under it.
  if (phone) {
    await press('#zoom-fit');
    const a = { x: c.x - 60, y: c.y + 40 };
    const wa = await toWorld(page, a);
    const vb0 = await page.evaluate(() => document.getElementById('map').getAttribute('viewBox').split(' ').map(Number));
    await touch('touchStart', [[a.x - 25, a.y], [a.x + 25, a.y]]);
    for (let i = 1; i <= 6; i++) await touch('touchMove', [[a.x - 25 - i * 10, a.y], [a.x + 25 + i * 10, a.y]]);
    await touch('touchEnd', []);
    const vb1 = await page.evaluate(() => document.getElementById('map').getAttribute('viewBox').split(' ').map(Number));
    assert(vb1[2] < vb0[2] * 0.6, `a pinch zooms in (${vb0[2]} → ${vb1[2]})`);
    const pa = await toScreen(page, wa);
    near(pa.x, a.x, 3, 'the pinched point stays under the fingers (x)');
    near(pa.y, a.y, 3, 'the pinched point stays under the fingers (y)');
    await checkLabels(page, 'phone after a pinch');
  }

  // Work zoomed in on the table, as a worker would.
  await press('#zoom-fit');
  const tc = await onSurface(page, layout, SURFACE, { x: 0, y: 0 });
  if (phone) await page.touchscreen.tap(tc.x, tc.y);
  else await page.mouse.dblclick(tc.x, tc.y);
  await page.waitForTimeout(50);

  // 4. Drag Plate from the tray onto the table: green under the finger or mouse, placed
  // where released.
  const plateLocal = { x: 0.05, y: -0.15 };
  const btn = await page.locator('.item-btn[data-item="Plate"]').boundingBox();
  const from = { x: btn.x + btn.width / 2, y: btn.y + btn.height / 2 };
  const to = await onSurface(page, layout, SURFACE, plateLocal);
  const down = phone ? (p) => touch('touchStart', [[p.x, p.y]]) : async (p) => { await page.mouse.move(p.x, p.y); await page.mouse.down(); };
  const move = phone ? (p) => touch('touchMove', [[p.x, p.y]]) : (p) => page.mouse.move(p.x, p.y);
  const up = phone ? () => touch('touchEnd', []) : () => page.mouse.up();
  await down(from);
  for (let i = 1; i <= 12; i++) await move({ x: from.x + ((to.x - from.x) * i) / 12, y: from.y + ((to.y - from.y) * i) / 12 });
  // (Touch moves reach the page at the next animation frame: wait for the last one.)
  await page.waitForSelector(`polygon.surface.allowed[data-surface="${SURFACE}"]`, { timeout: 2000 });
  assertEq(await page.locator('polygon.surface.allowed').count(), 1, `${vp.name}: one surface is green under the dragged item`);
  assertEq(await page.getAttribute('polygon.surface.allowed', 'data-surface'), SURFACE, `${vp.name}: the green surface is the one under the finger`);
  assert(await page.locator('.drag-chip').count() === 1, `${vp.name}: the dragged item's chip follows the finger`);
  if (!phone) assertEq(await page.locator('#ghost').count(), 1, 'desktop: a preview of the item follows the mouse');
  await shot(page, `crowd-${vp.name}-3-dragging`, { docs: `crowd-${vp.name}-3-dragging.png` });
  await up();
  await page.waitForSelector('#pending:not([hidden])');
  assertEq(await page.locator('.drag-chip').count(), 0, `${vp.name}: the chip is gone after the drop`);
  assertEq(await page.evaluate(() => document.querySelector('.item-btn[data-item="Plate"]').getAttribute('aria-pressed')), 'false', `${vp.name}: the drop did not toggle the tray button`);
  await step('Plate dropped', '4-dropped');

  // 5. Turn it: a two-finger twist (phone) or the keys (desktop), then confirm.
  if (phone) {
    const theta0 = await page.evaluate(() => Number(/turned (-?\d+)°/.exec(document.getElementById('pending-text').textContent)[1]));
    const vbA = await page.evaluate(() => document.getElementById('map').getAttribute('viewBox').split(' ').map(Number));
    const m = await mapCentre(page);
    const r = 70;
    await touch('touchStart', [[m.x - r, m.y], [m.x + r, m.y]]);
    for (let i = 1; i <= 9; i++) {
      const a = (-Math.PI / 2) * (i / 9); // the fingers turn anticlockwise on the screen
      await touch('touchMove', [[m.x - r * Math.cos(a), m.y - r * Math.sin(a)], [m.x + r * Math.cos(a), m.y + r * Math.sin(a)]]);
    }
    await touch('touchEnd', []);
    const theta1 = await page.evaluate(() => Number(/turned (-?\d+)°/.exec(document.getElementById('pending-text').textContent)[1]));
    near(wrap(((theta1 - theta0) * Math.PI) / 180), Math.PI / 2, 0.05, 'a quarter twist anticlockwise turns the item +90°');
    const vbB = await page.evaluate(() => document.getElementById('map').getAttribute('viewBox').split(' ').map(Number));
    near(vbB[2] / vbA[2], 1, 0.02, 'a twist at constant spread does not zoom');
  } else {
    await page.keyboard.press('q');
    await page.keyboard.press('q');
  }
  await press('#confirm');
  await page.waitForSelector('#placed-list li.saved');

  // 6. Help text follows the input in use.
  if (phone) assertEq(await helpShown(page), ['touch'], 'phone: the help speaks of touch');
  else {
    await page.mouse.move(20, 20);
    await page.mouse.move(30, 30);
    assertEq(await helpShown(page), ['pointer'], 'desktop: the help speaks of the mouse');
  }

  // 7. Fork: phone — tap it, press and hold on the floor, carry it to the table (green),
  // lift; desktop — choose it, hover (green), click.
  const forkLocal = { x: -0.25, y: -0.15 };
  const forkAt = await onSurface(page, layout, SURFACE, forkLocal);
  if (phone) {
    await page.tap('.item-btn[data-item="Fork"]');
    // The hold starts on the bare floor near the table (wherever this configuration has some).
    const floor = await page.evaluate(({ x, y }) => {
      const box = document.getElementById('map').getBoundingClientRect();
      const tools = document.querySelector('.map-tools').getBoundingClientRect();
      for (let r = 50; r <= 200; r += 10) {
        for (let k = 0; k < 24; k++) {
          const p = { x: x + r * Math.cos((k * Math.PI) / 12), y: y + r * Math.sin((k * Math.PI) / 12) };
          if (p.x < box.left + 5 || p.x > box.right - 5 || p.y < box.top + 5 || p.y > Math.min(box.bottom, window.innerHeight) - 5) continue;
          if (p.x >= tools.left && p.x <= tools.right && p.y >= tools.top && p.y <= tools.bottom) continue;
          const e = document.elementFromPoint(p.x, p.y);
          if (e && (e.id === 'map' || (e.classList && e.classList.contains('room')))) return p;
        }
      }
      return null;
    }, forkAt);
    assert(floor, 'there is bare floor near the table to start the hold on');
    await touch('touchStart', [[floor.x, floor.y]]);
    await page.waitForTimeout(500);
    for (let i = 1; i <= 8; i++) await touch('touchMove', [[floor.x + ((forkAt.x - floor.x) * i) / 8, floor.y + ((forkAt.y - floor.y) * i) / 8]]);
    await page.waitForSelector(`polygon.surface.allowed[data-surface="${SURFACE}"]`, { timeout: 2000 });
    assertEq(await page.locator('polygon.surface.allowed').count(), 1, 'phone: after a hold, the surface under the finger is green');
    await touch('touchEnd', []);
  } else {
    await press('.item-btn[data-item="Fork"]');
    assertEq(await page.getAttribute('.item-btn[data-item="Fork"]', 'aria-pressed'), 'true', 'desktop: a click on the tray chooses the item (right after a drag too)');
    await page.mouse.move(forkAt.x, forkAt.y);
    await page.waitForSelector(`polygon.surface.allowed[data-surface="${SURFACE}"]`, { timeout: 2000 });
    assertEq(await page.locator('polygon.surface.allowed').count(), 1, 'desktop: hovering the table turns it green');
    await page.mouse.click(forkAt.x, forkAt.y);
  }
  await page.waitForSelector('#pending:not([hidden])');
  // The turn handle is a target of at least 24 px at this zoom; on the phone a finger drags
  // it a quarter turn, to straight above the item on the screen (world +90°).
  const hb = await page.locator('#rot-handle').boundingBox();
  assert(hb.width >= 24 && hb.height >= 24, `${vp.name}: the turn handle is at least 24 px (${hb.width.toFixed(0)} × ${hb.height.toFixed(0)})`);
  if (phone) {
    const h0 = { x: hb.x + hb.width / 2, y: hb.y + hb.height / 2 };
    const a0 = Math.atan2(h0.y - forkAt.y, h0.x - forkAt.x), rr = Math.hypot(h0.x - forkAt.x, h0.y - forkAt.y);
    const a1 = -Math.PI / 2;
    const da = Math.atan2(Math.sin(a1 - a0), Math.cos(a1 - a0));
    await touch('touchStart', [[h0.x, h0.y]]);
    for (let i = 1; i <= 8; i++) await touch('touchMove', [[forkAt.x + rr * Math.cos(a0 + (da * i) / 8), forkAt.y + rr * Math.sin(a0 + (da * i) / 8)]]);
    await touch('touchEnd', []);
    await page.waitForTimeout(100);
  }
  await shot(page, `crowd-${vp.name}-6-carried`, { docs: `crowd-${vp.name}-6-carried.png` });
  await page.waitForTimeout(300);
  await press('#confirm');
  await page.waitForFunction(() => document.querySelectorAll('#placed-list li.saved').length === 2);

  // 8. Spoon and Cup with the keyboard alone: the help turns to the keys.
  for (const item of ['Spoon', 'Cup']) {
    await page.focus(`.item-btn[data-item="${item}"]`);
    await page.keyboard.press('Enter');
    assertEq(await helpShown(page), ['keyboard'], `${vp.name}: the help speaks of the keys once they are used`);
    await page.selectOption('#surface-select', SURFACE);
    await page.focus('#put-here');
    await page.keyboard.press('Enter');
    await page.waitForSelector('#pending:not([hidden])');
    await page.keyboard.press(item === 'Spoon' ? 'ArrowLeft' : 'ArrowRight');
    await page.keyboard.press('Enter');
  }

  // 9. The completion code: one line, inside the screen, copied by its button.
  await page.waitForSelector('#done:not([hidden])', { timeout: 20000 });
  const code = (await page.textContent('#completion-code')).trim();
  const cb = await page.locator('#completion-code').boundingBox();
  const lh = await page.evaluate(() => parseFloat(getComputedStyle(document.getElementById('completion-code')).fontSize));
  assert(cb.height < lh * 1.8, `${vp.name}: the completion code ${code} stays on one line (${cb.height.toFixed(0)} px tall, font ${lh} px)`);
  assert(cb.x >= 0 && cb.x + cb.width <= vp.viewport.width, `${vp.name}: the code fits the screen (${cb.x.toFixed(0)}–${(cb.x + cb.width).toFixed(0)})`);
  await press('#copy-code');
  await page.waitForFunction(() => document.getElementById('copy-said').textContent !== '');
  assertEq(await page.evaluate(() => navigator.clipboard.readText()), code, `${vp.name}: the copy button copies the code`);
  await step('done', '5-done');

  // 10. Through the API: exactly what was placed, where it was released.
  const { data } = await http(server.base, `/api/v1/sessions/${saved.sessionId}`, { token: saved.token });
  const got = data.placements.slice().sort((a, b) => a.seq - b.seq);
  assertEq(got.map((p) => [p.seq, p.item, p.surface]), [[0, 'Plate', SURFACE], [1, 'Fork', SURFACE], [2, 'Spoon', SURFACE], [3, 'Cup', SURFACE]], `${vp.name}: stored placements`);
  assertEq(data.session.completion_code, code, `${vp.name}: the code shown is the stored one`);
  near(got[0].pose.x, plateLocal.x, 0.02, `${vp.name}: Plate x where dropped`);
  near(got[0].pose.y, plateLocal.y, 0.02, `${vp.name}: Plate y where dropped`);
  near(got[0].pose.theta, phone ? Math.PI / 2 : Math.PI / 6, phone ? 0.05 : 1e-6, `${vp.name}: Plate turned as asked`);
  near(got[1].pose.x, forkLocal.x, 0.02, `${vp.name}: Fork x where released`);
  near(got[1].pose.y, forkLocal.y, 0.02, `${vp.name}: Fork y where released`);
  const th = surfaceWorld(layout, SURFACE).pose.theta;
  if (phone) near(Math.abs(wrap(got[1].pose.theta - (Math.PI / 2 - th))), 0, 0.1, 'phone: Fork turned to world +90° by a finger on the handle');
  near(got[2].pose.x, -0.02 * Math.cos(th), 0.002, `${vp.name}: Spoon one key step left of the centre`);
  near(got[3].pose.x, 0.02 * Math.cos(th), 0.002, `${vp.name}: Cup one key step right of the centre`);
  // The view in the API frame matches the page's (relative() is the inverse of compose()).
  const back = relative(surfaceWorld(layout, SURFACE).pose, compose(surfaceWorld(layout, SURFACE).pose, got[0].pose));
  near(back.x, got[0].pose.x, 1e-9, 'pose algebra round trip');
  con.check(`the crowd page (${vp.name})`);
  await context.close();
}
