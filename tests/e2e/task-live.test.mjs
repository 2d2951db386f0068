// The task page stays live: it is open on a trained task while, through the API only, a
// researcher imports more demonstrations and retrains; the page then shows the new
// template version (its number, the placements it was trained on, the models table and
// the plans) without a reload and without polling, from the task's SSE stream
// (GET /api/v1/tasks/{id}/template/events).
import { ADMIN, asAdmin, startServer, launch, http, watchConsole, shot, taskByName, assert, assertEq } from './lib.mjs';

async function templateVersion(base, id) {
  const r = await http(base, `/api/v1/tasks/${id}/template`);
  return r.status === 200 ? Number(r.data.version) : null;
}

async function until(what, fn, ms = 90_000) {
  const deadline = Date.now() + ms;
  for (;;) {
    const v = await fn();
    if (v) return v;
    assert(Date.now() < deadline, `${what} within ${ms / 1000} s`);
    await new Promise((r) => setTimeout(r, 250));
  }
}

export default async function taskLive() {
  const server = await startServer();
  const { browser, close } = await launch();
  try {
    const task = await taskByName(server.base, 'napkin');
    const v0 = await until(`task ${task.name} trained`, () => templateVersion(server.base, task.id));

    const context = await asAdmin(await browser.newContext({ viewport: { width: 1280, height: 900 } }));
    const page = await context.newPage();
    const con = watchConsole(page);
    const requests = [];
    page.on('request', (r) => { if (r.url().includes('/api/v1/')) requests.push(new URL(r.url()).pathname); });
    await page.goto(`${server.base}/dashboard/task?id=${task.id}`);
    await page.waitForSelector('#models-table');
    await page.waitForSelector('.live-state[data-state="live"]', { timeout: 15_000 });
    await page.waitForSelector('#plan-optimal li.step');
    const shown = () => page.evaluate(() => ({
      meta: document.querySelector('#template > p')?.textContent || '',
      placements: document.getElementById('placement-count')?.textContent || '',
      models: document.querySelectorAll('#models-table tbody tr').length,
      plan: [...document.querySelectorAll('#plan-optimal li.step')].map((li) => li.textContent),
    }));
    const before = await shown();
    assert(before.meta.includes(`version ${v0}`), `the page shows version ${v0} at load (${before.meta})`);
    assert(before.models > 0 && before.plan.length > 0, 'the page shows models and a plan at load');
    // A marker that a reload would wipe.
    await page.evaluate(() => { window.__spatNoReload = 'still here'; });
    const streams = requests.filter((p) => p.endsWith('/template/events')).length;
    assertEq(streams, 1, 'the page opened the task\'s template stream once');
    // Idle, it does not poll.
    requests.length = 0;
    await page.waitForTimeout(3000);
    assertEq(requests, [], 'no API request while nothing changes');

    // Through the API only: three more demonstrations (copies of stored sessions, so they
    // are valid in the task's configurations), then a retrain.
    const stored = await http(server.base, `/api/v1/tasks/${task.id}/placements`, { token: ADMIN });
    assertEq(stored.status, 200, 'the admin reads the placements');
    const bySession = new Map();
    for (const p of stored.data) {
      if (!bySession.has(p.session_id)) bySession.set(p.session_id, []);
      bySession.get(p.session_id).push(p);
    }
    const sessions = [...bySession.values()].slice(0, 3).map((ps, k) => ({
      external_id: `task-live-${k}`,
      configuration_id: ps[0].configuration_id,
      placements: ps.map((p) => ({ item: p.item, surface: p.surface, pose: p.pose, seq: p.seq })),
    }));
    const added = sessions.reduce((n, s) => n + s.placements.length, 0);
    const imported = await http(server.base, `/api/v1/tasks/${task.id}/import`, { method: 'POST', token: ADMIN, body: sessions });
    assertEq(imported.status, 201, `the import is stored (${JSON.stringify(imported.data)})`);
    const t = Date.now();
    const job = await http(server.base, `/api/v1/tasks/${task.id}/train`, { method: 'POST', token: ADMIN });
    assertEq(job.status, 202, 'the retrain is queued');
    const v1 = await until('a new template version', async () => {
      const v = await templateVersion(server.base, task.id);
      return v !== null && v > v0 ? v : null;
    });
    const total = (await http(server.base, `/api/v1/tasks/${task.id}`)).data.placements;
    assertEq(total, Number(before.placements) + added, 'the task counts the imported placements');

    // The open page shows it, without a reload.
    await page.waitForFunction((v) => (document.querySelector('#template > p')?.textContent || '').includes(`version ${v}`), v1, { timeout: 30_000 });
    const ms = Date.now() - t;
    await page.waitForFunction((n) => document.getElementById('placement-count')?.textContent === String(n), total, { timeout: 15_000 });
    await page.waitForSelector('#plan-optimal li.step');
    const after = await shown();
    assertEq(await page.evaluate(() => window.__spatNoReload), 'still here', 'the task page was not reloaded');
    assert(after.models > 0 && after.plan.length > 0, 'models and a plan after the update');
    const trained = await http(server.base, `/api/v1/tasks/${task.id}/template`);
    assert(after.meta.includes(`trained on ${trained.data.placements} placements`), `the page shows what version ${v1} was trained on (${after.meta})`);
    // What the page fetched after the event: the new template, the task and its plans; no
    // second stream.
    assert(!requests.some((p) => p.endsWith('/template/events')), `no new stream was opened (${requests.join(', ')})`);
    assert(requests.some((p) => p === `/api/v1/tasks/${task.id}/template`), 'the page fetched the new template');
    assert(requests.some((p) => p === `/api/v1/tasks/${task.id}/plan`), 'the page recomputed the plans');
    console.log(`  task-live: version ${v0} → ${v1} on the open page ${ms} ms after the retrain was queued`);
    await shot(page, 'task-live', { fullPage: true });
    con.check('the live task page');
  } finally {
    await close();
    await server.stop();
  }
}
