// The dashboards' template, plan and search views against canned answers in the shapes of
// src/learn (Model, FittedDataset, Plan) and the search module, served through playwright's
// request interception: the views are wired and counted before the real endpoints exist.
// When the server itself lists an endpoint in /openapi.json, the real one is used instead
// and dashboard.test.mjs checks it.
import path from 'node:path';
import { SHOTS, asAdmin, startServer, launch, http, watchConsole, checkA11y, shot, taskByName, assert, assertEq, ADMIN } from './lib.mjs';

const ref = (kind, name) => ({ kind, name });
const pose = (x, y, theta = 0) => ({ x, y, theta });
const cov = (sx, sy) => [[sx * sx, 0.2 * sx * sy, 0], [0.2 * sx * sy, sy * sy, 0], [0, 0, 0.01]];

function model(key, item, reference, pi, psi, mean, extra = {}) {
  const phi = 0.5 * (pi / 1.1) + 0.5 * psi;
  return { key, item, reference, pi, psi, phi, valid: pi <= 1.1, n: 40, k: 2, log_likelihood: -12.5, iterations: 9, converged: true, cluster: 0, cluster_size: 30, mean, covariance: cov(0.04, 0.03), ...extra };
}

function fitted(m, seed) {
  // Two clusters: the chosen one around the mean, a second one off to the side.
  let s = seed;
  const rnd = () => ((s = (s * 16807) % 2147483647) / 2147483647) - 0.5;
  const points = [], labels = [];
  for (let i = 0; i < 30; i++) { points.push({ pose: pose(m.mean.x + rnd() * 0.08, m.mean.y + rnd() * 0.06, 0), before: false, session: i + 1 }); labels.push(0); }
  for (let i = 0; i < 10; i++) { points.push({ pose: pose(m.mean.x + 0.4 + rnd() * 0.2, m.mean.y - 0.3 + rnd() * 0.2, 0), before: true, session: 31 + i }); labels.push(1); }
  return {
    dataset: { key: m.key, item: m.item, reference: m.reference, points, kept: true },
    labels,
    components: [{ weight: 0.75, mean: [m.mean.x, m.mean.y, 0], covariance: cov(0.04, 0.03) }, { weight: 0.25, mean: [m.mean.x + 0.4, m.mean.y - 0.3, 0], covariance: cov(0.12, 0.1) }],
    cluster_pis: [m.pi, m.pi * 3],
    selection: { k: 2, folds: 10, cap: 10, scores: [] },
    fit: { k: 2, n: 40, iterations: 9, converged: true },
  };
}

export default async function wiring() {
  const server = await startServer();
  const { browser, close } = await launch();
  try {
    const task = await taskByName(server.base, 'table');
    const models = [
      model('Plate|poi:Chair', 'Plate', ref('poi', 'Chair'), 0.31, 0.0, pose(0.0, 0.42, 0)),
      model('Fork|item:Plate', 'Fork', ref('item', 'Plate'), 0.22, 0.1, pose(-0.2, 0.0, Math.PI / 2)),
      model('Spoon|item:Plate', 'Spoon', ref('item', 'Plate'), 0.25, 0.1, pose(0.2, 0.0, Math.PI / 2)),
      model('Cup|item:Plate', 'Cup', ref('item', 'Plate'), 0.4, 0.3, pose(0.22, 0.18, 0)),
      model('Cup|surface:Dining Table', 'Cup', ref('surface', 'Dining Table'), 1.8, 0.0, pose(0.3, 0.1, 0)),
    ].sort((a, b) => a.phi - b.phi || a.pi - b.pi);
    const template = { version: 3, task_id: task.id, status: 'trained', placements: 200, pins: [{ task_id: task.id, item: 'Cup', reference_kind: 'item', reference_name: 'Plate', created_at: Date.UTC(2026, 0, 6) }], trained_at: Date.UTC(2026, 0, 5), template: { params: { alpha: 0.5, delta: 1.1 }, items: ['Cup', 'Fork', 'Plate', 'Spoon'], total_placements: 200, min_points: 10, models, datasets: models.map((m, i) => fitted(m, 17 + i)), pruned: [], failed: [] } };
    const plan = (kind, alpha, delta) => {
      const order = kind === 'optimal' ? ['Plate', 'Fork', 'Spoon', 'Cup'] : ['Fork', 'Spoon', 'Plate', 'Cup'];
      const steps = order.map((item) => { const m = models.find((x) => x.item === item && x.valid); return { item, reference: m.reference, pi: m.pi, phi: m.phi, valid: true, pinned: false }; });
      return { kind, steps, cost: steps.reduce((a, s) => a + (kind === 'optimal' ? s.phi : s.pi), 0), total_pi: 1.18, total_phi: 1.0, used_all_models: false, complete: true, unplaced: [], note: `α ${alpha}, δ ${delta}` };
    };

    // An environment with snapshots, so the search view has something to rank.
    const created = await http(server.base, '/api/v1/environments', { method: 'POST', token: ADMIN, body: { name: 'Mock flat', surfaces: ['Counter', 'Dining Table', 'Shelf'], items: ['Plate', 'Cup'] } });
    const envId = created.data.environment.id;
    const t0 = Date.UTC(2026, 0, 5, 8);
    for (let i = 0; i < 6; i++) {
      await http(server.base, `/api/v1/environments/${envId}/snapshots`, { method: 'POST', token: created.data.robot_token, body: { surface: ['Counter', 'Dining Table', 'Shelf'][i % 3], observed_at: t0 + i * 30 * 60e3, items: i % 2 ? ['Plate'] : [] } });
    }
    const HOUR = 3600e3;
    // The shape of src/search/query.rs: Suggestion { surfaces: [RankedSurface] }.
    const search = (strategy) => {
      const base = [
        { rank: 1, surface: 'Counter', score: 0.71, probability: 0.71, mu: 5 * HOUR, last_seen: t0 + 2.5 * HOUR, observations: 2, present: true },
        { rank: 2, surface: 'Dining Table', score: 0.42, probability: 0.42, mu: 2 * HOUR, last_seen: t0 + 1.5 * HOUR, observations: 1, present: false },
        { rank: 3, surface: 'Shelf', score: 1, probability: 1, mu: null, last_seen: t0, observations: 1, present: true },
      ];
      const surfaces = strategy === 'random' ? base.slice().reverse().map((x, i) => ({ ...x, rank: i + 1, score: 1 / 3 })) : base;
      return { item: 'Plate', at: t0 + 3 * HOUR, strategy, seed: strategy.includes('random') ? 7 : null, suggestion: surfaces[0].surface, surfaces };
    };

    const context = await asAdmin(await browser.newContext({ viewport: { width: 1280, height: 900 }, deviceScaleFactor: 1 }));
    const page = await context.newPage();
    const con = watchConsole(page);
    const seen = { plan: [] };
    const real = (await http(server.base, '/openapi.json')).data;
    await page.route('**/openapi.json', async (route) => {
      const doc = JSON.parse(JSON.stringify(real));
      for (const p of ['/api/v1/tasks/{id}/template', '/api/v1/tasks/{id}/plan', '/api/v1/environments/{id}/search']) doc.paths[p] = doc.paths[p] || { get: {} };
      delete doc.paths['/api/v1/tasks/{id}/template/datasets']; // the template carries its datasets
      await route.fulfill({ json: doc });
    });
    await page.route(/\/api\/v1\/tasks\/\d+\/template(\?|$)/, (route) => route.fulfill({ json: template }));
    await page.route(/\/api\/v1\/tasks\/\d+\/plan\?/, (route) => {
      const u = new URL(route.request().url());
      seen.plan.push(u.search);
      route.fulfill({ json: plan(u.searchParams.get('strategy'), u.searchParams.get('alpha'), u.searchParams.get('delta')) });
    });
    await page.route(/\/api\/v1\/environments\/\d+\/search\?/, (route) => route.fulfill({ json: search(new URL(route.request().url()).searchParams.get('strategy')) }));

    // Dashboard: the template state shows up.
    await page.goto(server.base + '/dashboard');
    await page.waitForSelector('#tasks-table');
    assert((await page.textContent('#tasks-table')).includes('5 models, 4 valid'), 'the dashboard shows the template state');

    // Task page: models table, template figures, plans, fitted datasets.
    await page.goto(`${server.base}/dashboard/task?id=${task.id}`);
    await page.waitForSelector('#models-table');
    await page.waitForSelector('#plan-optimal ol.plan li');
    await page.waitForSelector('#datasets-fitted');
    assertEq(await page.locator('#models-table tbody tr').count(), models.length, 'one row per model');
    assertEq(await page.locator('#models-table tbody tr.valid').count(), 4, 'valid models are marked');
    assertEq(await page.locator('#template svg.chart').count(), 2, 'two template figures (standalone, about a chair): everything chains to the chair');
    assertEq(await page.locator('#template svg[data-chart="template-Chair"] .shape.mark').count(), 5, 'the template about a chair shows the chair and the four items');
    assertEq(await page.locator('#template svg[data-chart="template-standalone-Chair"] .shape.mark').count(), 4, 'the standalone template shows the four items');
    assert((await page.textContent('#template')).includes('pinned hypothesis: Cup | Plate (item)'), 'the pinned hypothesis is shown');
    assertEq((await page.locator('#plan-optimal ol.plan li').allTextContents()).map((t) => t.split(' | ')[0]), ['Plate', 'Fork', 'Spoon', 'Cup'], 'optimal plan steps in order');
    assertEq(await page.locator('#plan-greedy ol.plan li').count(), 4, 'greedy plan has four steps');
    assertEq(await page.locator('#datasets .card').count(), models.length, 'one plot per dataset');
    assertEq(await page.locator('#datasets svg.chart .point.mark').count(), models.length * 40, 'every point drawn');
    assertEq(await page.locator('#datasets svg.chart .ellipse').count(), models.length * 2, 'a 2-σ ellipse per cluster');
    assertEq(await page.locator('#datasets svg.chart .ellipse.chosen').count(), models.length, 'the chosen cluster per dataset');
    assertEq(await page.locator('#datasets svg.chart .mean').count(), models.length, 'the chosen mean marked per dataset');
    // α and δ recompute through the API.
    await page.fill('#alpha', '0.2');
    await page.fill('#delta', '0.9');
    await page.click('#plan-form button[type="submit"]');
    await page.waitForFunction(() => /α 0\.2, δ 0\.9/.test(document.getElementById('plan-optimal')?.textContent || ''), null, { timeout: 5000 }).catch(async (e) => { throw new Error(e.message + ' plan text: ' + (await page.textContent('#plans')) + ' requests: ' + JSON.stringify(seen.plan)); });
    assert(seen.plan.some((q) => q.includes('alpha=0.2') && q.includes('delta=0.9')), 'the plan was requested with the new α and δ');
    await checkA11y(page, '/dashboard/task with a template');
    await shot(page, 'wiring-task', { fullPage: true });
    await page.locator('#template .card').nth(1).screenshot({ path: path.join(SHOTS, 'wiring-template-figure.png') });

    // Environment page: TPM bars, baselines, persistence curves.
    await page.goto(`${server.base}/dashboard/environment?id=${envId}`);
    await page.waitForSelector('svg[data-chart="tpm-ranking-Cup"]');
    for (const item of ['Plate', 'Cup']) assertEq(await page.locator(`svg[data-chart="tpm-ranking-${item}"] .mark`).count(), 3, `one TPM bar per surface for ${item}`);
    await page.waitForSelector('#strategies');
    assertEq(await page.locator('#strategies tbody tr').count(), 5, 'TPM and four baselines');
    assertEq(await page.locator('svg[data-chart="persistence-curves"] .mark').count(), 3, 'one persistence curve per surface');
    await checkA11y(page, '/dashboard/environment with search');
    await shot(page, 'wiring-environment', { fullPage: true });
    con.check('the dashboards with mocked endpoints');
    await context.close();
  } finally {
    await close();
    await server.stop();
  }
}
