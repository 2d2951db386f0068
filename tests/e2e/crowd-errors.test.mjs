// The crowd page when the server says no: a 422 (refused placement) gives the item back
// with a message; a 429 (rate limit) and a 503 are retried with the same sequence number;
// the stored session holds exactly one placement per item.
import { startServer, launch, http, watchConsole, checkA11y, taskByName, assert, assertEq } from './lib.mjs';

export default async function crowdErrors() {
  const server = await startServer();
  const { browser, close } = await launch();
  try {
    const task = await taskByName(server.base, 'dishes');
    const context = await browser.newContext({ viewport: { width: 1024, height: 768 }, deviceScaleFactor: 1 });
    const page = await context.newPage();
    const con = watchConsole(page);
    con.allow(/status of (422|429|503)/);
    // Answers injected in front of the real server, one per POST of a placement.
    const script = [
      { status: 422, body: { type: 'about:blank', title: 'Unprocessable Entity', status: 422, detail: 'pose: off the footprint (test)' } },
      { status: 429, body: { type: 'about:blank', title: 'Too Many Requests', status: 429, detail: 'slow down (test)' } },
      { status: 503, body: { type: 'about:blank', title: 'Service Unavailable', status: 503, detail: 'busy (test)' } },
    ];
    const posted = [];
    let block = false;
    await page.route(/\/api\/v1\/sessions\/\d+\/placements$/, async (route) => {
      const req = route.request();
      if (req.method() !== 'POST') return route.continue();
      posted.push(JSON.parse(req.postData()).seq);
      if (block) return route.abort('internetdisconnected');
      const next = script.shift();
      if (next) return route.fulfill({ status: next.status, contentType: 'application/problem+json', body: JSON.stringify(next.body) });
      return route.continue();
    });

    await page.goto(`${server.base}/crowd?task=${task.id}`);
    await page.waitForSelector('.item-btn');
    const items = task.items.map((i) => i.item);
    const place = async (item) => {
      await page.click(`.item-btn[data-item="${item}"]`);
      await page.selectOption('#surface-select', 'Sink Unit');
      await page.click('#put-here');
      await page.click('#confirm');
    };

    // 1st item: refused (422) → back in the list, with the server's reason.
    await place(items[0]);
    await page.waitForFunction(() => /refused/.test(document.getElementById('status').textContent));
    assert((await page.textContent('#status')).includes('off the footprint (test)'), 'the reason is shown');
    assertEq(await page.locator('#placed-list li').count(), 0, 'the refused placement is dropped');
    assertEq((await page.textContent(`.item-btn[data-item="${items[0]}"] .count`)).trim(), '1', 'the item is to place again');
    await checkA11y(page, 'crowd page after a refusal');

    // Again: 429 then 503, retried with the same seq until stored.
    await place(items[0]);
    await page.waitForSelector('#placed-list li.saved', { timeout: 20000 });
    assertEq(posted.slice(1), [posted[1], posted[1], posted[1]], 'retries reuse the sequence number');

    // The queue survives a reload: the 2nd item cannot be sent, the page reloads, resumes
    // it as waiting, and sends it with its seq once the server is reachable again.
    con.allow(/ERR_INTERNET_DISCONNECTED/);
    block = true;
    await place(items[1]);
    await page.waitForSelector('#placed-list li.queued');
    const queuedSeq = posted[posted.length - 1];
    await page.reload();
    await page.waitForSelector('#placed-list li.queued');
    assert((await page.textContent('#placed-list li.queued')).includes(items[1]), 'the unsent placement is back after the reload, waiting');
    block = false;
    await page.waitForFunction(() => document.querySelectorAll('#placed-list li.saved').length === 2, null, { timeout: 20000 });
    assertEq(posted[posted.length - 1], queuedSeq, 'sent after the reload with the seq it was given before');

    for (const item of items.slice(2)) {
      await place(item);
      await page.waitForFunction((n) => document.querySelectorAll('#placed-list li.saved').length === n, items.indexOf(item) + 1);
    }
    await page.waitForSelector('#done:not([hidden])', { timeout: 20000 });
    const saved = await page.evaluate(() => JSON.parse(localStorage.getItem(Object.keys(localStorage).find((k) => k.startsWith('spat.crowd.task.')))));
    const view = (await http(server.base, `/api/v1/sessions/${saved.sessionId}`, { token: saved.token })).data;
    assertEq(view.placements.map((p) => p.item).sort(), items.slice().sort(), 'exactly one stored placement per item');
    assertEq(view.placements.map((p) => p.surface), items.map(() => 'Sink Unit'), 'all on the sink unit');
    const seqs = view.placements.map((p) => p.seq);
    assertEq(new Set(seqs).size, seqs.length, 'sequence numbers are unique');
    con.check('the crowd page with refusals and retries');
    await context.close();
  } finally {
    await close();
    await server.stop();
  }
}
