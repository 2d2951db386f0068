// /dashboard/environment?id=: for each item, the surfaces ranked by P now (bars), the
// persistence curves P(t) per surface (thesis Fig. 7.1), the baselines' answers beside
// TPM's, the observation timeline and the last snapshots.
import { mountTokenBox } from '/static/auth.js';
import { follow, debounce, liveBadge } from '/static/live.js';

mountTokenBox('token-box', 'Environment data may be readable only with a token.');
document.addEventListener('spat:token', () => location.reload());

(async () => {
  const { api, apiAll, has, colour, escapeHtml: h, fmtTime } = SPAT;
  const $ = (id) => document.getElementById(id);
  const id = Number(new URLSearchParams(location.search).get('id'));
  const STRATEGIES = [
    ['tpm', 'TPM (persistence)'], ['last_seen', 'Last Seen'], ['most_frequent', 'Most Frequent'], ['random', 'Random'], ['tp_random', 'TP Random'],
  ];
  const HOUR = 3600e3;
  const pick = (o, keys) => { for (const k of keys) if (o && o[k] !== undefined) return o[k]; return undefined; };

  let env, snaps;
  try {
    if (!id) throw new Error('no environment id in the address (use /dashboard/environment?id=1)');
    const e = (await api(`/api/v1/environments/${id}`)).data;
    env = e.environment || e;
    snaps = await apiAll(`/api/v1/environments/${id}/snapshots`);
    snaps.sort((a, b) => a.observed_at - b.observed_at);
  } catch (e) {
    const f = $('fatal');
    f.textContent = e.status === 401 || e.status === 403
      ? `Reading this environment needs a token the server accepts (${e.message}): enter it in “Admin token” above.`
      : 'Cannot load the environment: ' + e.message;
    f.hidden = false;
    return;
  }
  document.title = `SPAT — environment ${env.name}`;
  $('title').textContent = `Environment: ${env.name}`;
  let last = snaps.length ? snaps[snaps.length - 1].observed_at : null;
  const summary = () => {
    $('summary-text').innerHTML = `${env.surfaces.length} surfaces, ${env.items.length} items, <span id="snapshot-count">${snaps.length}</span> snapshots${snaps.length ? ` from ${h(fmtTime(snaps[0].observed_at))} to ${h(fmtTime(last))}` : ''}${snaps.some((s) => s.out_of_order) ? `; ${snaps.filter((s) => s.out_of_order).length} arrived out of order` : ''}.`;
  };
  $('summary').innerHTML = '<p><span id="summary-text"></span> <span id="live"></span></p>';
  summary();

  const sel = $('item-select');
  for (const it of env.items) {
    const o = document.createElement('option');
    o.value = it;
    o.textContent = it;
    sel.appendChild(o);
  }
  const atInput = $('at');
  const toLocal = (ms) => { const d = new Date(ms - new Date(ms).getTimezoneOffset() * 60e3); return d.toISOString().slice(0, 16); };
  atInput.value = toLocal(last || Date.now());
  const hasSearch = await has('/api/v1/environments/{id}/search');
  let picked = false; // the user chose an item: keep it
  const tpmAt = new Map(); // item → TPM's ranked surfaces at the chosen time
  const finiteMu = (mu) => mu !== null && mu !== undefined && Number.isFinite(Number(mu)) && Number(mu) > 0;
  sel.addEventListener('change', () => { picked = true; detail(); });
  atInput.addEventListener('change', update);
  renderSnapshots();
  update();

  // Live: applied snapshots and changed suggestions arrive on the environment's stream
  // (GET /api/v1/environments/{id}/events); the page redraws without polling or reload.
  const redraw = debounce(() => {
    snaps.sort((a, b) => a.observed_at - b.observed_at || a.id - b.id);
    const newest = snaps.length ? snaps[snaps.length - 1].observed_at : null;
    // Follow the newest observation unless the user picked another time.
    if (atInput.value === toLocal(last || Date.now())) atInput.value = toLocal(newest || Date.now());
    last = newest;
    summary();
    renderSnapshots();
    update();
  }, 250);
  const seen = new Set(snaps.map((s) => s.id));
  // Suggestions change only when snapshots are applied, and the stream sends them after
  // the snapshots (and once on connect, for the state the page already shows): the redraw
  // a snapshot triggers fetches them, so `suggestion` events need no work of their own.
  follow(`/api/v1/environments/${id}/events`, (event, data) => {
    if (event === 'snapshot' && data && !seen.has(data.id)) {
      seen.add(data.id);
      snaps.push(data);
      redraw();
    }
  }, liveBadge($('live')));

  async function update() {
    const at = atTime();
    await rankings(at);
    if (!picked) {
      // Open on an item whose persistence curve says something (thesis Fig. 7.1): one with
      // a finite μ on some surface, not one never seen leaving anywhere (a flat P = 1).
      const telling = env.items.find((it) => (tpmAt.get(it) || []).some((s) => finiteMu(s.mu) && s.seen !== null && s.seen !== undefined));
      if (telling) sel.value = telling;
    }
    await detail();
  }

  function atTime() {
    return atInput.value ? new Date(atInput.value).getTime() : last || Date.now();
  }

  /** Every item's surfaces ranked: TPM's P (Eq. 7.3) when the server has search, else how
   *  often the item was seen on each surface. */
  async function rankings(at) {
    const box = $('rankings');
    box.innerHTML = '';
    if (!env.items.length) {
      box.innerHTML = '<p class="notice">The environment has no items.</p>';
      return;
    }
    if (!hasSearch) {
      const note = document.createElement('p');
      note.className = 'notice';
      note.id = 'search-none';
      note.textContent = "The search endpoint (GET /api/v1/environments/{id}/search) is not available on this server: the bars count how often each item was seen on each surface up to the chosen time, not TPM's P.";
      box.appendChild(note);
    }
    for (const item of env.items) {
      const card = document.createElement('div');
      card.className = 'card ranking';
      card.innerHTML = `<h3>${h(item)}</h3>`;
      if (hasSearch) {
        try {
          const { data } = await api(`/api/v1/environments/${id}/search?item=${encodeURIComponent(item)}&at=${at}&strategy=tpm`);
          const l = listOf(data);
          tpmAt.set(item, l);
          card.appendChild(Charts.figure(Charts.hbars(l.map((s, i) => ({ label: s.surface, value: s.p, colour: i === 0 ? colour(2) : colour(5), title: `${s.surface}: P = ${s.p.toFixed(3)}` })), {
            id: `tpm-ranking-${item}`, label: `P(${item} on each surface) by TPM`, xLabel: `P(${item} is there)`, xMax: 1, valueFormat: (v) => v.toFixed(2), width: 420,
          }), l[0] && l[0].p > 0 ? `Look first at ${l[0].surface}.` : `${item} was never seen: no suggestion from TPM.`));
        } catch (e) {
          card.insertAdjacentHTML('beforeend', `<p class="notice">${h(e.message)}</p>`);
        }
      } else {
        const counts = new Map(env.surfaces.map((s) => [s, 0]));
        for (const s of snaps) if (s.observed_at <= at && s.items.includes(item)) counts.set(s.surface, (counts.get(s.surface) || 0) + 1);
        const data = [...counts.entries()].map(([label, value]) => ({ label, value })).sort((a, b) => b.value - a.value);
        card.appendChild(Charts.figure(Charts.hbars(data.map((d, i) => Object.assign(d, { colour: colour(i === 0 && d.value > 0 ? 2 : 5) })), {
          id: `seen-counts-${item}`, label: `Times ${item} was seen per surface`, xLabel: `times seen (count)`, integer: true, width: 420,
        })));
      }
      box.appendChild(card);
    }
  }

  async function detail() {
    const item = sel.value;
    const at = atTime();
    renderTimeline(item);
    if (!item) {
      $('search').innerHTML = '';
      $('curves').innerHTML = '';
      return;
    }
    if (hasSearch) await renderSearch(item, at);
    else {
      $('search').innerHTML = '<p class="muted">TPM and the baselines answer here once the server has the search endpoint.</p>';
      $('curves').innerHTML = '<p class="notice" id="curves-none">No persistence models on this server yet (they come with the search endpoint).</p>';
    }
  }

  function listOf(data) {
    const l = Array.isArray(data) ? data : data.suggestions || data.ranking || data.surfaces || data.results || [];
    // src/search: Suggestion {suggestion, surfaces: [RankedSurface {rank, surface, score,
    // probability, mu (ms, null = ∞ or never seen), last_seen, observations, present}]}.
    return l.map((s) => ({
      surface: s.surface || s.name,
      p: Number(pick(s, ['probability', 'p', 'P', 'score']) ?? 0),
      score: pick(s, ['score']),
      observations: pick(s, ['observations']),
      mu: pick(s, ['mu', 'μ', 'mean_ms', 'mu_ms']),
      seen: pick(s, ['last_seen', 't_last', 'last_seen_at', 't']),
    }));
  }

  async function renderSearch(item, at) {
    const box = $('search');
    box.innerHTML = '<p class="muted">Asking the server…</p>';
    const answers = {};
    for (const [s] of STRATEGIES) {
      try {
        const { data } = await api(`/api/v1/environments/${id}/search?item=${encodeURIComponent(item)}&at=${at}&strategy=${s}`);
        answers[s] = listOf(data);
      } catch (e) {
        answers[s] = { error: e.message };
      }
    }
    box.innerHTML = '';
    const tpm = answers.tpm;
    const rows = STRATEGIES.map(([s, label]) => {
      const a = answers[s];
      if (!Array.isArray(a)) return `<tr><th scope="row">${h(label)}</th><td colspan="2">${h(a.error)}</td></tr>`;
      return `<tr><th scope="row">${h(label)}</th><td>${a[0] ? h(a[0].surface) : '—'}</td><td>${a.slice(0, 4).map((x) => `${h(x.surface)}${s === 'tpm' || s === 'tp_random' ? ` (P ${x.p.toFixed(2)})` : ''}`).join(' › ')}</td></tr>`;
    });
    const t = SPAT.scrollBox(`<table class="data" id="strategies"><caption>Each strategy's answer for ${h(item)}</caption><thead><tr><th scope="col">Strategy</th><th scope="col">Look first at</th><th scope="col">Ranking, best first</th></tr></thead><tbody>${rows.join('')}</tbody></table>`, 'Answers of the strategies');
    box.appendChild(t);
    renderCurves(item, at, Array.isArray(tpm) ? tpm : []);
  }

  /** P(t) = exp(−(t − t_is) / μ) per surface (Eq. 7.3), from TPM's μ and last-seen times. */
  function renderCurves(item, at, tpm) {
    const box = $('curves');
    box.innerHTML = '';
    const withMu = tpm.filter((s) => s.seen !== undefined && s.seen !== null && s.mu !== undefined);
    if (!withMu.length) {
      box.innerHTML = `<p class="notice">No persistence model for ${h(item)} yet (it needs to be seen on a surface).</p>`;
      return;
    }
    const finite = withMu.map((s) => Number(s.mu)).filter((m) => Number.isFinite(m) && m > 0);
    const horizon = Math.min(Math.max(finite.length ? 3 * Math.max(...finite) : 24 * HOUR, 2 * HOUR), 30 * 24 * HOUR);
    const series = withMu.map((s, i) => {
      const mu = s.mu === null || s.mu === 'inf' || s.mu === 'Infinity' ? Infinity : Number(s.mu);
      const pts = [];
      for (let j = 0; j <= 80; j++) {
        const t = at + (j / 80) * horizon;
        const p = t < s.seen ? 1 : Number.isFinite(mu) ? Math.exp(-(t - Number(s.seen)) / mu) : 1;
        pts.push({ x: (t - at) / HOUR, y: p });
      }
      return { label: `${s.surface}${Number.isFinite(mu) ? ` (μ ${(mu / HOUR).toFixed(1)} h)` : ' (μ = ∞, never seen leaving)'}`, colour: colour(i), dash: i % 2 ? '6 3' : null, points: pts };
    });
    // Why a curve is flat or a cliff: μ = ∞ when the item was never seen leaving the surface
    // (no removal observed yet), μ = 0 when every stay ended before the next look.
    const flat = withMu.filter((s) => s.mu === null || s.mu === 'inf' || s.mu === 'Infinity' || !Number.isFinite(Number(s.mu)));
    const cliff = withMu.filter((s) => Number(s.mu) === 0);
    const notes = [];
    if (flat.length) notes.push(`Flat at P = 1 on ${flat.map((s) => h(s.surface)).join(', ')}: ${h(item)} was never seen leaving ${flat.length === 1 ? 'it' : 'them'}, so μ = ∞ until a removal is observed (Eq. 7.3).`);
    if (cliff.length) notes.push(`P drops at once on ${cliff.map((s) => h(s.surface)).join(', ')}: μ = 0, every stay seen there ended before the next observation.`);
    if (notes.length) box.insertAdjacentHTML('afterbegin', `<p class="flat-note" id="flat-note">${notes.join(' ')}</p>`);
    box.appendChild(Charts.figure(Charts.lines(series, {
      id: 'persistence-curves', label: `Persistence curves of ${item}`, xLabel: 'hours after the chosen time', yLabel: `P(${item} still there)`, yMin: 0, yMax: 1, xMin: 0, width: 640, height: 320,
    }), 'P(t) = exp(−(t − t_last seen)/μ) per surface (thesis Eq. 7.3, Fig. 7.1).'));
  }

  function renderTimeline(item) {
    const box = $('timeline');
    box.innerHTML = '';
    if (!snaps.length) {
      box.innerHTML = '<p class="notice">No snapshots yet.</p>';
      return;
    }
    const rows = [...new Set(env.surfaces.concat(snaps.map((s) => s.surface)))];
    const t0 = snaps[0].observed_at;
    const events = snaps.map((s) => ({
      t: (s.observed_at - t0) / HOUR, row: s.surface,
      colour: s.items.includes(item) ? colour(2) : '#b9c0c8', stroke: s.out_of_order ? '#b42318' : null,
      title: `${fmtTime(s.observed_at)} ${s.surface}: ${s.items.join(', ') || 'nothing'}${s.out_of_order ? ' (out of order)' : ''}`,
    }));
    box.appendChild(Charts.figure(Charts.timeline(rows, events, {
      id: 'snapshot-timeline', label: 'Observation snapshots per surface over time', xLabel: `hours since ${fmtTime(t0)}`, width: 720,
      legend: [{ label: `${item || 'item'} seen`, colour: colour(2) }, { label: 'not seen', colour: '#b9c0c8' }],
    }), 'One dot per snapshot; green when the chosen item was on the surface.'));
  }

  function renderSnapshots() {
    const box = $('snapshots');
    const lastN = snaps.slice(-15).reverse();
    if (!lastN.length) {
      box.innerHTML = '<p class="notice">No snapshots yet. A robot posts them to POST /api/v1/environments/{id}/snapshots.</p>';
      return;
    }
    box.innerHTML = '';
    box.appendChild(SPAT.scrollBox(`<table class="data" id="snapshot-table"><caption class="visually-hidden">Last snapshots</caption><thead><tr><th scope="col">Observed</th><th scope="col">Surface</th><th scope="col">Items seen</th><th scope="col">Kind</th></tr></thead><tbody>${lastN.map((s) => `<tr><td>${h(fmtTime(s.observed_at))}</td><td>${h(s.surface)}</td><td>${h(s.items.join(', ') || '—')}</td><td>${h(s.kind)}${s.out_of_order ? ' (out of order)' : ''}</td></tr>`).join('')}</tbody></table>`, 'Last snapshots table'));
  }
})();
