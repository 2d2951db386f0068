// The crowd page end to end: on a phone-sized screen, place every item of the
// table-setting task by clicking, turn items by keys and by dragging, reload midway (the
// session resumes), lose the connection once (the placement is queued and retried with the
// same seq), place the last item with the keyboard alone, finish, and check through the API
// that exactly the placed items are stored with the right surfaces and sequence numbers.
import { ADMIN, startServer, launch, http, watchConsole, checkA11y, shot, taskByName, assert, assertEq } from './lib.mjs';

const SURFACE = 'Dining Table';

function compose(a, b) {
  const c = Math.cos(a.theta), s = Math.sin(a.theta);
  return { x: a.x + c * b.x - s * b.y, y: a.y + s * b.x + c * b.y, theta: a.theta + b.theta };
}

function surfaceWorld(layout, name) {
  for (const r of layout.rooms) for (const s of r.surface) if (s.name === name) return { pose: compose(r.position, s.position), footprint: s.footprint };
  throw new Error('no surface ' + name);
}

/** Screen coordinates of a point given in a surface's frame. */
async function screenOf(page, layout, surface, local) {
  const s = surfaceWorld(layout, surface);
  const w = compose(s.pose, { x: local.x, y: local.y, theta: 0 });
  return page.evaluate(({ x, y }) => {
    const svg = document.getElementById('map');
    const p = svg.createSVGPoint();
    p.x = x;
    p.y = -y;
    const q = p.matrixTransform(svg.getScreenCTM());
    return { x: q.x, y: q.y };
  }, w);
}

async function session(page) {
  return page.evaluate(() => {
    const k = Object.keys(localStorage).find((x) => x.startsWith('spat.crowd.task.'));
    return JSON.parse(localStorage.getItem(k));
  });
}

const near = (a, b, eps, msg) => assert(Math.abs(a - b) <= eps, `${msg}: ${a} ≈ ${b} (±${eps})`);
const wrap = (a) => Math.atan2(Math.sin(a), Math.cos(a));

export default async function crowd() {
  const server = await startServer();
  const { browser, close } = await launch();
  try {
    const task = await taskByName(server.base, 'table');
    const items = task.items.map((i) => i.item);
    assertEq(items.slice().sort(), ['Cup', 'Fork', 'Plate', 'Spoon'], 'the table task places Cup, Plate, Fork, Spoon');

    const context = await browser.newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 1, hasTouch: true });
    const page = await context.newPage();
    const con = watchConsole(page);
    // No bias (thesis §5.3.1): the crowd page never asks for others' placements or a model.
    const forbidden = [];
    page.on('request', (r) => {
      if (/\/api\/v1\/tasks\/\d+\/(placements|template|plan)|\/search\?|\/environments/.test(r.url())) forbidden.push(r.url());
    });

    // The chooser lists the tasks.
    await page.goto(server.base + '/crowd');
    await page.waitForSelector('#task-list a');
    assertEq(await page.locator('#task-list a').count(), 4, 'the chooser lists the 4 demo tasks');
    await checkA11y(page, 'crowd chooser');

    // Start a session for the table task (by name, as a link would give the id).
    await page.goto(server.base + '/crowd?task=table');
    await page.waitForSelector('#session:not([hidden]) polygon[data-surface]');
    await page.waitForSelector('.item-btn');
    const saved0 = await session(page);
    assert(saved0 && saved0.sessionId && saved0.token, 'session id and token are kept in localStorage');
    const view0 = await http(server.base, `/api/v1/sessions/${saved0.sessionId}`, { token: saved0.token });
    assertEq(view0.status, 200, 'the session exists on the server');
    const layout = view0.data.configuration.layout;
    const surfaces = layout.rooms.flatMap((r) => r.surface.map((s) => s.name));
    assertEq(await page.locator('polygon[data-surface]').count(), surfaces.length, 'every surface of the configuration is drawn');
    assertEq(await page.locator('polygon.poi').count(), layout.rooms.flatMap((r) => r.surface.flatMap((s) => s.poi || [])).length, 'every POI is drawn');
    assert((await page.locator('text.poi-label').allTextContents()).includes('Chair 1') || (await page.locator('text.poi-label').count()) > 0, 'POIs carry names');
    assertEq(await page.locator('.item-btn').count(), 4, 'four items to place');
    assertEq(await page.locator('svg .item').count(), 0, 'no placements are shown before the user places any (no bias)');
    await checkA11y(page, 'crowd page, start');
    await shot(page, 'crowd-start');

    // Pan with a mouse drag, zoom with a two-finger pinch (CDP touch events), back with Fit.
    const vb = () => page.evaluate(() => document.getElementById('map').getAttribute('viewBox').split(' ').map(Number));
    const home = await vb();
    const box = await page.locator('#map').boundingBox();
    const mx = box.x + box.width / 2, my = box.y + box.height / 2;
    await page.mouse.move(mx, my);
    await page.mouse.down();
    await page.mouse.move(mx + 60, my + 40, { steps: 5 });
    await page.mouse.up();
    const panned = await vb();
    assert(panned[0] < home[0] && panned[1] < home[1] && panned[2] === home[2], `dragging pans the map (${home} → ${panned})`);
    assertEq(await page.locator('#pending:not([hidden])').count(), 0, 'a drag does not place anything');
    const cdp = await context.newCDPSession(page);
    const touch = (type, pts) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: pts.map(([x, y], id) => ({ x, y, id })) });
    await touch('touchStart', [[mx - 30, my], [mx + 30, my]]);
    for (let i = 1; i <= 5; i++) await touch('touchMove', [[mx - 30 - i * 12, my], [mx + 30 + i * 12, my]]);
    await touch('touchEnd', []);
    const pinched = await vb();
    assert(pinched[2] < panned[2] * 0.6, `a pinch zooms in (${panned[2]} → ${pinched[2]})`);
    const beforeTap = await vb();
    await page.touchscreen.tap(mx, my);
    assert((await vb())[2] < beforeTap[2], 'a tap with no item chosen zooms in');
    await page.focus('#map');
    const beforeKey = await vb();
    await page.keyboard.press('ArrowRight');
    const keyed = await vb();
    assert(keyed[0] > beforeKey[0] && keyed[2] === beforeKey[2], 'the arrow keys pan the focused map');
    await page.keyboard.press('+');
    assert((await vb())[2] < keyed[2], '+ zooms the focused map in');
    await page.click('#zoom-fit');
    assertEq(await vb(), home, 'Fit restores the whole home');

    const plan = [
      { item: 'Plate', local: { x: 0.0, y: -0.2 } },
      { item: 'Fork', local: { x: -0.25, y: -0.2 } },
      { item: 'Spoon', local: { x: 0.25, y: -0.2 } },
      { item: 'Cup', local: { x: 0.3, y: 0.05 } },
    ];
    const fp = surfaceWorld(layout, SURFACE).footprint;
    for (const p of plan) assert(Math.abs(p.local.x) < fp.width / 2 && Math.abs(p.local.y) < fp.depth / 2, 'test points lie on the table');

    // Zoom in on the table with the wheel so the clicks are precise on a small screen.
    const c = await screenOf(page, layout, SURFACE, { x: 0, y: 0 });
    await page.mouse.move(c.x, c.y);
    for (let i = 0; i < 4; i++) await page.mouse.wheel(0, -250);
    await page.waitForTimeout(100);

    // 1. Plate: click item, hover (green), click to place, turn with keys, confirm.
    await page.click('.item-btn[data-item="Plate"]');
    assertEq(await page.getAttribute('.item-btn[data-item="Plate"]', 'aria-pressed'), 'true', 'the chosen item is pressed');
    let at = await screenOf(page, layout, SURFACE, plan[0].local);
    await page.mouse.move(at.x, at.y);
    assert(await page.locator(`polygon.surface.allowed[data-surface="${SURFACE}"]`).count() === 1, 'hovering the table with an item turns it green');
    assert(await page.locator('#ghost').count() === 1, 'a preview of the item follows the mouse');
    await page.mouse.click(at.x, at.y);
    await page.waitForSelector('#pending:not([hidden])');
    await page.keyboard.press('e');
    await page.keyboard.press('e');
    await checkA11y(page, 'crowd page, pending placement');
    await shot(page, 'crowd-pending', { docs: 'crowd-phone.png' });
    await page.click('#confirm');
    await page.waitForSelector('#placed-list li.saved');

    // 2. Fork: place by clicking, turn by dragging the handle a quarter turn.
    await page.click('.item-btn[data-item="Fork"]');
    at = await screenOf(page, layout, SURFACE, plan[1].local);
    await page.mouse.click(at.x, at.y);
    await page.waitForSelector('#rot-handle');
    const hb = await page.locator('#rot-handle').boundingBox();
    const hx = hb.x + hb.width / 2, hy = hb.y + hb.height / 2;
    const r = Math.hypot(hx - at.x, hy - at.y);
    // Screen y grows downwards: a point straight "above" the item is +90° in the world.
    await page.mouse.move(hx, hy);
    await page.mouse.down();
    await page.mouse.move(at.x + r * 0.7, at.y - r * 0.7, { steps: 4 });
    await page.mouse.move(at.x, at.y - r, { steps: 4 });
    await page.mouse.up();
    await page.click('#confirm');
    await page.waitForFunction(() => document.querySelectorAll('#placed-list li.saved').length === 2);

    // Reload midway: the session resumes with both placements and the counts left.
    await page.reload();
    await page.waitForSelector('.item-btn');
    await page.waitForFunction(() => document.querySelectorAll('#placed-list li.saved').length === 2);
    const saved1 = await session(page);
    assertEq(saved1.sessionId, saved0.sessionId, 'the reload resumed the same session');
    assertEq(await page.locator('.item-btn:not([disabled])').count(), 2, 'two items left after the reload');
    assertEq(await page.locator('svg .item.placed').count(), 2, 'the two own placements are drawn after the reload');
    assert((await page.textContent('#status')).includes('resumed'), 'the status says the session resumed');

    // 3. Spoon, with the connection lost: it is queued, then sent with the same seq.
    const c2 = await screenOf(page, layout, SURFACE, { x: 0, y: 0 });
    await page.mouse.move(c2.x, c2.y);
    for (let i = 0; i < 4; i++) await page.mouse.wheel(0, -250);
    // (Placed with a touch tap: phones have no hover.)
    await page.tap('.item-btn[data-item="Spoon"]');
    at = await screenOf(page, layout, SURFACE, plan[2].local);
    await page.touchscreen.tap(at.x, at.y);
    await page.waitForSelector('#pending:not([hidden])');
    con.allow(/ERR_INTERNET_DISCONNECTED|Failed to fetch|ERR_NETWORK_CHANGED/);
    await context.setOffline(true);
    await page.click('#confirm');
    await page.waitForSelector('#placed-list li.queued');
    await page.waitForFunction(() => /waiting/.test(document.getElementById('status').textContent));
    const queued = await session(page);
    assertEq(queued.outbox.map((p) => [p.item, p.seq]), [['Spoon', 2]], 'the unsent placement is kept in localStorage with its seq');
    await context.setOffline(false);
    await page.waitForFunction(() => document.querySelectorAll('#placed-list li.saved').length === 3, null, { timeout: 20000 });
    con.clearAllow();

    // 4. Cup with the keyboard alone: choose it, pick the surface, put it there, move, turn, confirm.
    await page.focus('.item-btn[data-item="Cup"]');
    await page.keyboard.press('Enter');
    assertEq(await page.getAttribute('.item-btn[data-item="Cup"]', 'aria-pressed'), 'true', 'Enter chooses the focused item');
    const tabTo = async (id) => {
      for (let i = 0; i < 12; i++) {
        if ((await page.evaluate(() => document.activeElement && document.activeElement.id)) === id) return;
        await page.keyboard.press('Tab');
      }
      throw new Error(`Tab never reached #${id}`);
    };
    await tabTo('surface-select');
    await page.selectOption('#surface-select', SURFACE);
    await tabTo('put-here');
    await page.keyboard.press('Enter');
    await page.waitForSelector('#pending:not([hidden])');
    for (let i = 0; i < 3; i++) await page.keyboard.press('ArrowRight');
    await page.keyboard.press('q');
    assertEq(await page.evaluate(() => document.activeElement.id), 'confirm', 'focus is on Confirm after putting the item');
    await page.keyboard.press('Enter');

    // Done: the completion code appears.
    await page.waitForSelector('#done:not([hidden])', { timeout: 20000 });
    const code = (await page.textContent('#completion-code')).trim();
    assert(code.length >= 4, 'a completion code is shown');
    assertEq(await page.locator('.item-btn:not([disabled])').count(), 0, 'nothing left to place');
    await checkA11y(page, 'crowd page, done');
    await shot(page, 'crowd-done');

    // Through the API: exactly the placed items, right surfaces, seqs 0..3 in order.
    const { status, data } = await http(server.base, `/api/v1/sessions/${saved0.sessionId}`, { token: saved0.token });
    assertEq(status, 200, 'session readable');
    const got = data.placements.slice().sort((a, b) => a.seq - b.seq);
    assertEq(got.map((p) => [p.seq, p.item, p.surface]), [[0, 'Plate', SURFACE], [1, 'Fork', SURFACE], [2, 'Spoon', SURFACE], [3, 'Cup', SURFACE]], 'stored placements');
    assertEq(data.remaining, [], 'nothing remains');
    assertEq(data.session.completion_code, code, 'the code shown is the stored one');
    const all = await http(server.base, `/api/v1/tasks/${task.id}/placements`, { token: ADMIN });
    assertEq(all.data.filter((p) => p.session_id === saved0.sessionId).length, 4, 'no duplicate placement after the retry');
    // Poses: where we clicked (±2 cm), turned as asked.
    for (const [i, p] of got.entries()) {
      const want = i === 3 ? { x: plan[3].local.x, y: plan[3].local.y } : plan[i].local;
      if (i === 3) {
        // Keyboard: put at the centre, three 2 cm steps to screen-right (world +x).
        const th = surfaceWorld(layout, SURFACE).pose.theta;
        near(p.pose.x, 0.06 * Math.cos(th), 0.002, 'Cup x after arrow keys');
        near(p.pose.y, -0.06 * Math.sin(th), 0.002, 'Cup y after arrow keys');
        near(p.pose.theta, Math.PI / 12, 1e-6, 'Cup turned 15° by Q');
        continue;
      }
      near(p.pose.x, want.x, 0.02, `${p.item} x`);
      near(p.pose.y, want.y, 0.02, `${p.item} y`);
    }
    near(got[0].pose.theta, -Math.PI / 6, 1e-6, 'Plate turned −30° by two E presses');
    const tableTheta = surfaceWorld(layout, SURFACE).pose.theta;
    near(Math.abs(wrap(got[1].pose.theta - wrap(Math.PI / 2 - tableTheta))), 0, 0.1, 'Fork turned to world +90° by the drag');
    near(got[2].pose.theta, 0, 1e-9, 'Spoon not turned');

    // A reload after completion shows the code again, not a new session.
    await page.reload();
    await page.waitForSelector('#done:not([hidden])');
    assertEq((await page.textContent('#completion-code')).trim(), code, 'the code survives a reload');
    con.check('the crowd page');
    assertEq(forbidden, [], 'the crowd page requested no placements of others, no template, no plan');
    await context.close();
  } finally {
    await close();
    await server.stop();
  }
}
