// The dashboards at a glance, at 390 × 844 (touch) and 1366 × 900: every page passes axe-core
// (target-size on) and the 24 px target check; wide tables scroll inside focusable regions.
// The environment page opens on an item whose persistence curve has a finite μ (thesis
// Fig. 7.1) and says why a flat curve is flat. The admin token box: typed once per tab,
// kept in sessionStorage only (not in the address, not in localStorage), sent as
// `Authorization: Bearer` on every dashboard API call; "Train now" retrains a task through
// POST /api/v1/tasks/{id}/train and follows GET /api/v1/jobs/{id} until the new version is
// live. Screenshots of each step go to the screenshot folder (and docs/screenshots).
import { ADMIN, asAdmin, startServer, launch, http, watchConsole, checkA11y, checkTargets, shot, taskByName, assert, assertEq, settled } from './lib.mjs';

const VIEWPORTS = [
  { name: 'phone', viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true },
  { name: 'desktop', viewport: { width: 1366, height: 900 }, hasTouch: false, isMobile: false },
];

async function waitTrained(base, tasks) {
  const deadline = Date.now() + 90_000;
  for (const t of tasks) {
    while ((await http(base, `/api/v1/tasks/${t.id}/template`)).status !== 200) {
      assert(Date.now() < deadline, `task ${t.name} trained within 90 s`);
      await new Promise((r) => setTimeout(r, 250));
    }
  }
}

export default async function dashboardAdmin() {
  const server = await startServer();
  const { browser, close } = await launch();
  try {
    const tasks = (await http(server.base, '/api/v1/tasks?limit=500')).data.items;
    await waitTrained(server.base, tasks);
    const envs = (await http(server.base, '/api/v1/environments?limit=500', { token: ADMIN })).data.items;
    assert(envs.length >= 1, 'the demo has an environment');
    const table = await taskByName(server.base, 'table');

    for (const vp of VIEWPORTS) {
      const context = await browser.newContext({ viewport: vp.viewport, deviceScaleFactor: 1, hasTouch: vp.hasTouch, isMobile: vp.isMobile });
      // The pages and the environment view as an operator who has entered the admin token
      // (environment data is private); the token box itself is tested in a fresh tab below.
      const operator = await asAdmin(await browser.newContext({ viewport: vp.viewport, deviceScaleFactor: 1, hasTouch: vp.hasTouch, isMobile: vp.isMobile }));
      let page = await operator.newPage();
      let con = watchConsole(page);
      con.allow(/status of (404|409)/);
      const pages = ['/dashboard', `/dashboard/task?id=${table.id}`, `/dashboard/task?id=${(await taskByName(server.base, 'napkin')).id}`, ...envs.map((e) => `/dashboard/environment?id=${e.id}`)];
      for (const url of pages) {
        await page.goto(server.base + url);
        await page.waitForSelector('svg.chart, svg.map-static');
        await settled(page);
        // Tables that scroll sideways can be reached and scrolled with the keyboard.
        const regions = await page.evaluate(() => [...document.querySelectorAll('table.data')].map((t) => {
          const p = t.parentElement;
          return { id: t.id, wrapped: p.classList.contains('table-scroll'), focusable: p.tabIndex === 0, label: p.getAttribute('aria-label') };
        }));
        for (const r of regions) assert(r.wrapped && r.focusable && r.label, `${vp.name} ${url}: table ${r.id} sits in a focusable, labelled scroll region`);
        await checkA11y(page, `${url} (${vp.name})`);
        await checkTargets(page, `${url} (${vp.name})`);
        const over = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
        assert(over <= 1, `${vp.name} ${url} does not overflow sideways (${over} px)`);
      }

      // The environment page: the default item has a finite μ; a flat curve says why.
      const env = envs[0];
      await page.goto(`${server.base}/dashboard/environment?id=${env.id}`);
      await page.waitForSelector('svg[data-chart="persistence-curves"]');
      const item = await page.inputValue('#item-select');
      const at = await page.evaluate(() => new Date(document.getElementById('at').value).getTime());
      const tpm = (await http(server.base, `/api/v1/environments/${env.id}/search?item=${encodeURIComponent(item)}&at=${at}&strategy=tpm`, { token: ADMIN })).data;
      assert(tpm.surfaces.some((s) => s.mu !== null && s.mu > 0 && s.last_seen !== null), `${vp.name}: the default item ${item} has a finite μ somewhere`);
      const legend = await page.locator('svg[data-chart="persistence-curves"] .legend text').allTextContents();
      assert(legend.some((t) => /μ \d/.test(t)), `${vp.name}: the curves' legend gives a finite μ (${legend.join(' | ')})`);
      await shot(page, `dashboard-environment-${vp.name}`, { fullPage: true, docs: `dashboard-environment-${vp.name}.png` });
      // An item seen but never seen leaving: μ = ∞, and the page says so.
      let flatItem = null;
      for (const it of env.items) {
        const r = (await http(server.base, `/api/v1/environments/${env.id}/search?item=${encodeURIComponent(it)}&at=${at}&strategy=tpm`, { token: ADMIN })).data;
        if (r.surfaces.some((s) => s.last_seen !== null && s.mu === null)) { flatItem = it; break; }
      }
      if (flatItem) {
        await page.selectOption('#item-select', flatItem);
        await page.waitForSelector('#flat-note');
        const note = await page.textContent('#flat-note');
        assert(/never seen leaving/.test(note), `${vp.name}: the flat curve of ${flatItem} is explained (${note})`);
        assert((await page.locator('svg[data-chart="persistence-curves"] .legend text').allTextContents()).some((t) => /never seen leaving/.test(t)), `${vp.name}: the legend marks μ = ∞`);
      }

      con.check(`the dashboards as an operator (${vp.name})`);
      await operator.close();
      page = await context.newPage();
      con = watchConsole(page);
      // Without a token the server refuses what is private (raw placements, datasets, the
      // environment list): those 401s are the access model working.
      con.allow(/status of (401|404|409)/);

      // The admin token box and Train now, on the task page.
      const sent = [];
      page.on('request', (r) => { if (r.url().includes('/api/v1/')) sent.push({ url: r.url(), auth: r.headers().authorization || null }); });
      await page.goto(`${server.base}/dashboard/task?id=${table.id}`);
      await page.waitForSelector('#train-now');
      assert(await page.locator('#train-now').isDisabled(), `${vp.name}: Train now waits for a token`);
      assert(sent.length > 0 && sent.every((r) => r.auth === null), `${vp.name}: without a token no request carries one`);
      // A few more placements, so the retrain has something new.
      const before = (await http(server.base, `/api/v1/tasks/${table.id}/template`)).data.version;
      await addSession(server.base, table);
      // The box opens by itself when the page was refused something (here: the task's raw
      // placements, which are a researcher's); open it only if it is still closed.
      if (!(await page.locator('.token-box details').evaluate((d) => d.open))) await page.click('.token-box summary');
      await page.fill('#admin-token', ADMIN);
      await page.click('.token-form button[type="submit"]');
      await page.waitForSelector('#train-now:not([disabled])');
      const store = await page.evaluate(() => ({ session: sessionStorage.getItem('spat.admin.token'), local: JSON.stringify(localStorage) }));
      assertEq(store.session, ADMIN, `${vp.name}: the token is kept in sessionStorage`);
      assert(!store.local.includes(ADMIN), `${vp.name}: the token is not in localStorage`);
      assertEq(await page.inputValue('#admin-token'), '', `${vp.name}: the field is cleared once the token is taken`);
      sent.length = 0;
      await page.click('#train-now');
      await page.waitForFunction(() => /Job \d+: (pending|running|succeeded)/.test(document.getElementById('train-state').textContent) || /is live/.test(document.getElementById('train-state').textContent));
      await shot(page, `dashboard-train-${vp.name}-running`, { docs: `dashboard-train-${vp.name}-running.png` });
      await page.waitForFunction(() => /is live/.test(document.getElementById('train-state').textContent), null, { timeout: 60000 });
      const said = await page.textContent('#train-state');
      const after = (await http(server.base, `/api/v1/tasks/${table.id}/template`)).data.version;
      assert(after > before, `${vp.name}: a new template version exists (${before} → ${after})`);
      assert(said.includes(`version ${after} is live`), `${vp.name}: the page says the new version is live (${said})`);
      assert(sent.some((r) => /\/train$/.test(r.url)) && sent.some((r) => /\/jobs\/\d+$/.test(r.url)), `${vp.name}: Train now posts the job and polls it`);
      const bad = sent.filter((r) => r.auth !== 'Bearer ' + ADMIN);
      assertEq(bad.map((r) => r.url), [], `${vp.name}: every dashboard API call carries the token`);
      assert(!page.url().includes(ADMIN), `${vp.name}: the token is never in the address`);
      await checkA11y(page, `task page after training (${vp.name})`);
      await checkTargets(page, `task page after training (${vp.name})`);
      await shot(page, `dashboard-train-${vp.name}-done`, { docs: `dashboard-train-${vp.name}-done.png` });
      // Another dashboard page of the same tab sends it too, without asking again.
      sent.length = 0;
      await page.goto(`${server.base}/dashboard`);
      await page.waitForSelector('#tasks-table');
      await settled(page);
      assert(sent.length > 0 && sent.every((r) => r.auth === 'Bearer ' + ADMIN), `${vp.name}: /dashboard sends the tab's token on its API calls`);
      assert((await page.textContent('.token-box summary')).includes('set for this tab'), `${vp.name}: the box says a token is set`);
      // A new tab (a new browsing context of the same profile) starts without it.
      const other = await context.newPage();
      await other.goto(`${server.base}/dashboard`);
      assertEq(await other.evaluate(() => sessionStorage.getItem('spat.admin.token')), null, `${vp.name}: a new tab has no token`);
      await other.close();
      // Forget: gone from the tab.
      await page.click('.token-box summary');
      // (/dashboard reloads with what the tab may now read.)
      await Promise.all([page.waitForEvent('load'), page.click('.token-forget')]);
      assertEq(await page.evaluate(() => sessionStorage.getItem('spat.admin.token')), null, `${vp.name}: Forget removes the token`);
      // Environment data behind a token (as a later server version will have it, simulated
      // here by answering 401 to calls without the admin token): the page says what is
      // needed, the box lists what was refused, and with the token the page shows the data.
      await page.route('**/api/v1/environments/**', (route) => {
        const auth = route.request().headers().authorization;
        if (auth === 'Bearer ' + ADMIN) return route.continue();
        return route.fulfill({ status: 401, contentType: 'application/problem+json', body: JSON.stringify({ type: 'about:blank', title: 'Unauthorized', status: 401, detail: 'a bearer token is required' }) });
      });
      con.allow(/status of 401/);
      await page.goto(`${server.base}/dashboard/environment?id=${env.id}`);
      await page.waitForSelector('#fatal:not([hidden])');
      assert(/needs a token/.test(await page.textContent('#fatal')), `${vp.name}: the environment page says it needs a token`);
      assert((await page.textContent('.token-denied')).includes(`/api/v1/environments/${env.id}`), `${vp.name}: the token box lists what was refused`);
      await checkA11y(page, `environment page without a token (${vp.name})`);
      await shot(page, `dashboard-environment-${vp.name}-locked`, { docs: `dashboard-environment-${vp.name}-locked.png` });
      await page.fill('#admin-token', ADMIN);
      await Promise.all([page.waitForEvent('load'), page.click('.token-form button[type="submit"]')]);
      await page.waitForSelector('svg[data-chart="persistence-curves"]');
      assertEq(await page.locator('#fatal:not([hidden])').count(), 0, `${vp.name}: with the token the environment shows`);
      await page.unroute('**/api/v1/environments/**');
      await page.evaluate(() => sessionStorage.clear());
      con.check(`the dashboards (${vp.name})`);
      await context.close();
    }
  } finally {
    await close();
    await server.stop();
  }
}

/** One more complete crowd session of `task`, through the API. */
async function addSession(base, task) {
  const s = await http(base, `/api/v1/tasks/${task.id}/sessions`, { method: 'POST' });
  assert(s.status === 201 || s.status === 200, `a session starts (${s.status})`);
  const layout = s.data.configuration.layout;
  const surface = layout.rooms.flatMap((r) => r.surface).find((x) => x.name === 'Dining Table') || layout.rooms[0].surface[0];
  let seq = 0;
  for (const it of s.data.items) {
    for (let k = 0; k < it.count; k++) {
      const r = await http(base, `/api/v1/sessions/${s.data.session.id}/placements`, { method: 'POST', token: s.data.token, body: { item: it.item, surface: surface.name, pose: { x: 0.05 * seq - 0.1, y: -0.1, theta: 0 }, seq } });
      assert(r.status === 201 || r.status === 200, `placement stored (${r.status} ${JSON.stringify(r.data)})`);
      seq += 1;
    }
  }
  const done = await http(base, `/api/v1/sessions/${s.data.session.id}/complete`, { method: 'POST', token: s.data.token });
  assertEq(done.status, 200, 'the session completes');
}
