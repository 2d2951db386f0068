// Pushed changes end to end: an environment page and the dashboard stay open while a robot
// posts snapshots through the API; the new snapshots appear on both pages without a reload
// (the SSE streams, read with fetch streaming and the tab's token). Also: a figure's
// "Download SVG" button saves a standalone SVG document.
import fs from 'node:fs';
import { ADMIN, asAdmin, startServer, launch, http, watchConsole, shot, assert, assertEq } from './lib.mjs';

export default async function live() {
  const server = await startServer();
  const { browser, close } = await launch();
  try {
    const context = await asAdmin(await browser.newContext({ viewport: { width: 1280, height: 900 }, acceptDownloads: true }));
    const created = await http(server.base, '/api/v1/environments', { method: 'POST', token: ADMIN, body: { name: 'Live flat', surfaces: ['Counter', 'Shelf'], items: ['Cup'] } });
    assertEq(created.status, 201, 'environment created');
    const envId = created.data.environment.id;
    const robot = created.data.robot_token;
    const t0 = Date.UTC(2026, 0, 5, 8, 0, 0);
    const post = (i, surface, items) => http(server.base, `/api/v1/environments/${envId}/snapshots`, { method: 'POST', token: robot, body: { surface, observed_at: t0 + i * 10 * 60e3, items } });
    assertEq((await post(0, 'Counter', ['Cup'])).status, 201, 'first snapshot stored');

    // The environment page, open before the robot posts again.
    const page = await context.newPage();
    const con = watchConsole(page);
    await page.goto(`${server.base}/dashboard/environment?id=${envId}`);
    await page.waitForSelector('#snapshot-count');
    assertEq(await page.textContent('#snapshot-count'), '1', 'one snapshot at load');
    await page.waitForSelector('.live-state[data-state="live"]', { timeout: 15_000 });
    // A marker that a reload would wipe.
    await page.evaluate(() => { window.__spatNoReload = 'still here'; });

    // The dashboard too, in a second tab.
    const dash = await context.newPage();
    await dash.goto(`${server.base}/dashboard`);
    await dash.waitForSelector(`#env-${envId}-snapshots`);
    await dash.evaluate(() => { window.__spatNoReload = 'still here'; });
    await dash.waitForFunction(() => /Live:/.test(document.getElementById('live').textContent));

    const t = Date.now();
    assertEq((await post(1, 'Shelf', ['Cup'])).status, 201, 'second snapshot stored');
    assertEq((await post(2, 'Counter', [])).status, 201, 'third snapshot stored');
    await page.waitForFunction(() => document.getElementById('snapshot-count')?.textContent === '3', null, { timeout: 15_000 });
    const pageMs = Date.now() - t;
    await dash.waitForFunction((id) => document.getElementById(`env-${id}-snapshots`)?.textContent === '3', envId, { timeout: 15_000 });
    const dashMs = Date.now() - t;
    assertEq(await page.evaluate(() => window.__spatNoReload), 'still here', 'the environment page was not reloaded');
    assertEq(await dash.evaluate(() => window.__spatNoReload), 'still here', 'the dashboard was not reloaded');
    // The newest snapshot is in the "last snapshots" table.
    await page.waitForFunction(() => /Shelf/.test(document.getElementById('snapshots').textContent));
    console.log(`  live: snapshots on the open environment page after ${pageMs} ms, on the dashboard after ${dashMs} ms`);
    await shot(page, 'environment-live', { fullPage: true });

    // Download SVG: the first figure's button saves a standalone SVG document.
    const button = page.locator('figure.chart button.download-svg').first();
    await button.waitFor();
    const [download] = await Promise.all([page.waitForEvent('download'), button.click()]);
    const file = await download.path();
    const svg = fs.readFileSync(file, 'utf8');
    assert(/\.svg$/.test(download.suggestedFilename()), `an .svg file name (${download.suggestedFilename()})`);
    assert(svg.startsWith('<?xml'), 'an XML document');
    assert(/<svg[^>]*xmlns="http:\/\/www\.w3\.org\/2000\/svg"/.test(svg), 'an SVG root with its namespace');
    assert(/style="[^"]*fill:/.test(svg), 'styles inlined, so the file renders without the page');
    assert(/class="[^"]*mark/.test(svg), 'the figure\'s marks are in the file');
    // The saved file is well-formed SVG to the browser's own XML parser.
    const parsed = await page.evaluate((text) => {
      const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
      return { error: doc.getElementsByTagName('parsererror').length, root: doc.documentElement.localName, marks: doc.querySelectorAll('.mark').length };
    }, svg);
    assertEq(parsed.error, 0, 'the saved SVG parses');
    assertEq(parsed.root, 'svg', 'its root is <svg>');
    assert(parsed.marks > 0, 'with the figure\'s marks');
    con.check('the live environment page');
  } finally {
    await close();
    await server.stop();
  }
}
