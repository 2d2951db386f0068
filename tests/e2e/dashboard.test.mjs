// The dashboards end to end: open each page against the demo and assert that the
// charts exist and hold the expected number of marks, that the pages pass axe-core without
// serious violations and log no console errors. Screenshots go to the screenshot folder.
import { ADMIN, asAdmin, startServer, launch, http, watchConsole, checkA11y, shot, shotOf, taskByName, assert, assertEq } from './lib.mjs';

const marks = (page, chart) => page.locator(`svg[data-chart="${chart}"] .mark`).count();

export default async function dashboards() {
  const server = await startServer();
  const { browser, close } = await launch();
  try {
    const context = await asAdmin(await browser.newContext({ viewport: { width: 1280, height: 900 }, deviceScaleFactor: 1 }));
    const page = await context.newPage();
    const con = watchConsole(page);
    // A task that is not trained answers 404/409 on its template: that is the "not trained
    // yet" state, not an error of the page.
    const openapi = (await http(server.base, '/openapi.json')).data;
    const has = (p) => Object.prototype.hasOwnProperty.call(openapi.paths, p);
    con.allow(/status of (404|409)/);

    // The demo has no robot: make one environment with a few snapshots, as a robot would.
    const created = await http(server.base, '/api/v1/environments', { method: 'POST', token: ADMIN, body: { name: 'E2E Apartment', surfaces: ['Counter', 'Dining Table', 'Shelf'], items: ['Plate', 'Cup'] } });
    assertEq(created.status, 201, 'environment created');
    const envId = created.data.environment.id;
    const t0 = Date.UTC(2026, 0, 5, 8, 0, 0);
    const seen = [['Counter', ['Plate', 'Cup']], ['Dining Table', []], ['Shelf', []], ['Counter', ['Plate']], ['Dining Table', ['Cup']], ['Counter', []], ['Dining Table', ['Plate', 'Cup']], ['Shelf', ['Cup']], ['Dining Table', ['Plate']], ['Counter', ['Plate']]];
    for (const [i, [surface, items]] of seen.entries()) {
      const r = await http(server.base, `/api/v1/environments/${envId}/snapshots`, { method: 'POST', token: created.data.robot_token, body: { surface, observed_at: t0 + i * 20 * 60e3, items } });
      assert(r.status === 201 || r.status === 200, `snapshot ${i} stored (${r.status} ${JSON.stringify(r.data)})`);
    }

    const tasks = (await http(server.base, '/api/v1/tasks?limit=500')).data.items;
    // The demo's crowd triggers a retrain per task: wait for the templates, so the pages
    // and the API agree (no race with the workers).
    if (has('/api/v1/tasks/{id}/template')) {
      const deadline = Date.now() + 90_000;
      for (const t of tasks) {
        while ((await http(server.base, `/api/v1/tasks/${t.id}/template`)).status !== 200) {
          assert(Date.now() < deadline, `task ${t.name} trained within 90 s`);
          await new Promise((r) => setTimeout(r, 250));
        }
      }
    }
    const envs = (await http(server.base, '/api/v1/environments?limit=500', { token: ADMIN })).data.items;

    // /dashboard
    await page.goto(server.base + '/dashboard');
    await page.waitForSelector('#tasks-table');
    assertEq(await page.locator('#tasks-table tbody tr').count(), tasks.length, 'one row per task');
    assertEq(await marks(page, 'placements-per-task'), tasks.length, 'one bar per task');
    assert(await page.locator('svg[data-chart="placements-per-task"] .axis-title').count() >= 1, 'the bar chart has axis titles');
    if (envs.length) {
      await page.waitForSelector('#envs-table');
      assertEq(await marks(page, 'snapshots-per-environment'), envs.length, 'one bar per environment');
    }
    await checkA11y(page, '/dashboard');
    await shot(page, 'dashboard', { fullPage: true, docs: 'dashboard.png' });

    // /dashboard/task for the table task and the napkin task.
    for (const name of ['table', 'napkin']) {
      const task = await taskByName(server.base, name);
      const placements = (await http(server.base, `/api/v1/tasks/${task.id}/placements`, { token: ADMIN })).data;
      await page.goto(`${server.base}/dashboard/task?id=${task.id}`);
      await page.waitForSelector('svg[data-chart="placements-map"]');
      await page.waitForSelector('#datasets .card');
      assertEq(await marks(page, 'placements-map'), placements.length, `${name}: every placement drawn in one configuration`);
      assertEq(await page.locator('.legend-list li').count(), task.items.length, `${name}: a legend entry per item`);
      const pairs = new Map();
      for (const p of placements) pairs.set(`${p.item}|${p.surface}`, (pairs.get(`${p.item}|${p.surface}`) || 0) + 1);
      const kept = [...pairs.values()].filter((n) => n >= 0.05 * placements.length);
      if (await page.locator('#datasets-raw').count()) {
        assertEq(await page.locator('#datasets .card').count(), kept.length, `${name}: one raw dataset plot per (item, surface) with ≥ 5 % of the points`);
        assertEq(await page.locator('#datasets svg.chart .mark').count(), kept.reduce((a, b) => a + b, 0), `${name}: every point of a kept dataset is drawn`);
      } else {
        assert(await page.locator('#datasets svg.chart .ellipse').count() > 0, `${name}: dataset plots carry 2-σ ellipses`);
        assert(await page.locator('#datasets svg.chart .mean').count() > 0, `${name}: dataset plots mark the chosen mean`);
      }
      if (has('/api/v1/tasks/{id}/template')) {
        const tpl = await http(server.base, `/api/v1/tasks/${task.id}/template`);
        if (tpl.status === 200) {
          assertEq(await page.locator('#models-table tbody tr').count(), (tpl.data.models || []).length, `${name}: one row per model`);
        } else {
          assert(await page.locator('#template-none').count() === 1, `${name}: untrained template says so`);
        }
      } else {
        assert((await page.textContent('#template')).includes('No template yet'), `${name}: missing template endpoint is explained`);
      }
      if (has('/api/v1/tasks/{id}/plan')) {
        await page.waitForSelector('#plan-optimal ol.plan li');
        await page.waitForSelector('#plan-greedy ol.plan li');
        const api = (await http(server.base, `/api/v1/tasks/${task.id}/plan?strategy=optimal&configuration_id=1`)).data;
        assertEq(await page.locator('#plan-optimal ol.plan li').count(), api.plan.steps.length, `${name}: one list entry per optimal step`);
        await page.waitForSelector('svg[data-chart="plan-map"]');
        assertEq(await marks(page, 'plan-map'), api.grounded.filter((s) => s.pose).length, `${name}: the grounded plan draws every placed item`);
        assertEq(await page.locator('svg[data-chart="plan-map"] .step-num').count(), api.grounded.filter((s) => s.pose).length, `${name}: steps are numbered`);
        if (name === 'napkin') await shotOf(page, 'section[aria-labelledby="plan-h"]', 'dashboard-plan-napkin', 'dashboard-plan.png');
        if (name === 'table') await shotOf(page, '#template .cards', 'dashboard-template-table', 'dashboard-template.png');
      }
      await checkA11y(page, `/dashboard/task (${name})`);
      await shot(page, `dashboard-task-${name}`, { fullPage: true, docs: name === 'table' ? 'dashboard-task.png' : undefined });
    }

    // /dashboard/environment for every environment.
    for (const e of envs) {
      const env = e.environment || e;
      const snaps = (await http(server.base, `/api/v1/environments/${env.id}/snapshots?limit=500`, { token: ADMIN })).data;
      await page.goto(`${server.base}/dashboard/environment?id=${env.id}`);
      if (snaps.total > 0) {
        await page.waitForSelector('svg[data-chart="snapshot-timeline"]');
        assertEq(await marks(page, 'snapshot-timeline'), snaps.total, `${env.name}: one dot per snapshot`);
      }
      if (has('/api/v1/environments/{id}/search')) {
        await page.waitForSelector('#strategies');
        assertEq(await page.locator('#strategies tbody tr').count(), 5, `${env.name}: TPM and the four baselines answer`);
      } else {
        for (const item of env.items) {
          await page.waitForSelector(`svg[data-chart="seen-counts-${item}"]`);
          assertEq(await marks(page, `seen-counts-${item}`), env.surfaces.length, `${env.name}: one bar per surface for ${item}`);
        }
      }
      await checkA11y(page, `/dashboard/environment (${env.name})`);
      await shot(page, `dashboard-environment-${env.id}`, { fullPage: true });
    }
    // On a phone: nothing overflows sideways.
    await page.setViewportSize({ width: 390, height: 844 });
    for (const url of ['/dashboard', `/dashboard/task?id=${(await taskByName(server.base, 'table')).id}`, `/dashboard/environment?id=${envId}`]) {
      await page.goto(server.base + url);
      await page.waitForSelector('svg.chart, svg.map-static');
      const over = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
      assert(over <= 1, `${url} fits a 390 px wide screen (overflows by ${over} px)`);
    }
    await shot(page, 'dashboard-phone');
    con.check('the dashboards');
    await context.close();
  } finally {
    await close();
    await server.stop();
  }
}
