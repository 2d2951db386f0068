// /dashboard/task?id=: every placement of a task drawn in one configuration (Fig. 5.6), the
// template (Fig. 5.9) with its models ranked (π, ψ, Φ, K, n, valid), the optimal and greedy
// plans with α and δ, and each dataset D(item | reference) as a scatter plot with its
// clusters' 2-σ ellipses and the chosen mean (Fig. 5.4). An admin retrains from here.
import { mountTokenBox, token } from '/static/auth.js';
import { follow, liveBadge } from '/static/live.js';

mountTokenBox('token-box', 'An admin token lets you retrain this task (Train now).');

(async () => {
  const { api, apiAll, apiOptional, has, el, flatten, bounds, drawLayout, drawItem, compose, colour, escapeHtml: h } = SPAT;
  const $ = (id) => document.getElementById(id);
  const id = Number(new URLSearchParams(location.search).get('id'));
  const DELTA_PRUNE = 0.05; // thesis §5.3.2 (docs/thesis-map.md): keep a dataset with at least 5 % of the task's placements
  const num = (v, d = 3) => (v === null || v === undefined || Number.isNaN(Number(v)) ? '—' : Number(v).toFixed(d));

  // Tolerant accessors: the template endpoints name fields π/pi, ψ/psi, Φ/phi...
  const M = {
    pi: (m) => pick(m, ['pi', 'π', 'rank']),
    psi: (m) => pick(m, ['psi', 'ψ']),
    phi: (m) => pick(m, ['phi', 'Φ', 'cost']),
    k: (m) => pick(m, ['k', 'K', 'components']),
    n: (m) => pick(m, ['n', 'points', 'size']),
    refKind: (m) => (m.reference && typeof m.reference === 'object' ? m.reference.kind || m.reference.type : m.reference_kind) || '',
    refName: (m) => (m.reference && typeof m.reference === 'object' ? m.reference.name : m.reference_name || m.reference) || '',
    mean: (m) => vec(m.mean || (m.placement && m.placement.mean) || m.pose),
    cov: (m) => m.covariance || (m.placement && m.placement.covariance) || null,
  };
  function pick(o, keys) {
    for (const k of keys) if (o && o[k] !== undefined && o[k] !== null) return o[k];
    return undefined;
  }
  function vec(v) {
    if (!v) return null;
    if (Array.isArray(v)) return { x: v[0], y: v[1], theta: v[2] || 0 };
    return { x: v.x, y: v.y, theta: v.theta || 0 };
  }
  const refLabel = (m) => `${M.refName(m)}${M.refKind(m) ? ' (' + M.refKind(m) + ')' : ''}`;

  let task, configs, placements, itemNames, footprints;
  try {
    if (!id) throw new Error('no task id in the address (use /dashboard/task?id=1)');
    task = (await api(`/api/v1/tasks/${id}`)).data;
    [configs, placements] = await Promise.all([
      apiAll(`/api/v1/worlds/${task.world_id}/configurations`),
      // Raw placements are a researcher's (docs/access.md): without such a token the page
      // still shows the template, plans and datasets' summary.
      api(`/api/v1/tasks/${id}/placements`).then((r) => r.data)
        .catch((e) => (e.status === 401 || e.status === 403 ? [] : Promise.reject(e))),
    ]);
    footprints = new Map((await apiAll('/api/v1/items').catch(() => [])).map((i) => [i.name, i.footprint]));
  } catch (e) {
    const f = $('fatal');
    f.textContent = e.status === 401 || e.status === 403
      ? `Reading this task needs a token the server accepts (${e.message}): enter it in “Admin token” above.`
      : 'Cannot load the task: ' + e.message;
    f.hidden = false;
    return;
  }
  itemNames = task.items.map((i) => i.item);
  const itemColour = (name) => colour(Math.max(0, itemNames.indexOf(name)));
  document.title = `SPAT — task ${task.name}`;
  $('title').textContent = `Task: ${task.name}`;
  $('desc').textContent = task.description || '';
  const summary = () => {
    $('summary-text').innerHTML = `${task.sessions} sessions (${task.completed_sessions} completed), <span id="placement-count">${task.placements}</span> placements of
    ${task.items.map((i) => `${h(i.item)}${i.count > 1 ? ' ×' + i.count : ''}`).join(', ')}; world ${task.world_id}, ${configs.length} configurations.
    <a href="/crowd?task=${task.id}">Demonstrate this task</a>.`;
  };
  $('summary').innerHTML = '<p><span id="summary-text"></span> <span id="live"></span></p>';
  summary();

  // ---- all placements in one configuration --------------------------------------------
  const sel = $('config-select');
  configs.forEach((c, i) => {
    const o = document.createElement('option');
    o.value = String(i);
    o.textContent = `${c.name} (${placements.filter((p) => p.configuration_id === c.id).length} placed in it)`;
    sel.appendChild(o);
  });
  sel.addEventListener('change', () => { drawPlacements(); if (typeof renderPlans === 'function' && template) renderPlans(); });
  drawPlacements();

  function surfacePose(flat, name) {
    const s = flat.surfaces.find((x) => x.name === name);
    return s ? s.pose : null;
  }

  function drawPlacements() {
    const box = $('placements');
    box.innerHTML = '';
    if (!configs.length) {
      box.innerHTML = '<p class="notice">The task\'s world has no configurations.</p>';
      return;
    }
    const cfg = configs[Number(sel.value) || 0];
    const flat = flatten(cfg.layout);
    const b = bounds(flat);
    const m = 0.3;
    const svg = el('svg', { class: 'map-static', id: 'placements-map', 'data-chart': 'placements-map', role: 'img', viewBox: `${b.x0 - m} ${-b.y1 - m} ${b.x1 - b.x0 + 2 * m} ${b.y1 - b.y0 + 2 * m}`,
      'aria-label': `All ${placements.length} placements of the task drawn in ${cfg.name}, coloured by item` });
    drawLayout(svg, flat, { poiLabels: false });
    const g = el('g', { class: 'marks' });
    let drawn = 0;
    for (const p of placements) {
      const sp = surfacePose(flat, p.surface);
      if (!sp) continue;
      const it = drawItem(p.item, compose(sp, p.pose), footprints.get(p.item), 'mark', `${p.item} on ${p.surface} (session ${p.session_id})`);
      it.style.setProperty('--c', itemColour(p.item));
      g.appendChild(it);
      drawn += 1;
    }
    svg.appendChild(g);
    const fig = Charts.figure(svg, `${drawn} placements from every session, each drawn on the same-named surface of ${cfg.name} (thesis Fig. 5.6). Axes: metres, north up.`);
    const legend = document.createElement('ul');
    legend.className = 'legend-list';
    legend.setAttribute('aria-label', 'Legend');
    for (const name of itemNames) {
      const li = document.createElement('li');
      li.innerHTML = `<span class="swatch" style="background:${itemColour(name)}" aria-hidden="true"></span>${h(name)} (${placements.filter((p) => p.item === name).length})`;
      legend.appendChild(li);
    }
    fig.appendChild(legend);
    box.appendChild(fig);
    // Zoom on the surface most placements went to (the dining table for the table tasks).
    const counts = new Map();
    for (const p of placements) counts.set(p.surface, (counts.get(p.surface) || 0) + 1);
    const top = [...counts.entries()].sort((a, b) => b[1] - a[1])[0];
    const ts = top && flat.surfaces.find((x) => x.name === top[0]);
    if (ts) {
      const cs = SPAT.corners(ts.pose, ts.footprint).concat(ts.poi.flatMap((q) => SPAT.corners(q.pose, q.footprint)));
      const zx0 = Math.min(...cs.map((c) => c.x)) - 0.25, zx1 = Math.max(...cs.map((c) => c.x)) + 0.25;
      const zy0 = Math.min(...cs.map((c) => c.y)) - 0.25, zy1 = Math.max(...cs.map((c) => c.y)) + 0.25;
      const zoom = svg.cloneNode(true);
      zoom.id = 'placements-zoom';
      zoom.setAttribute('data-chart', 'placements-zoom');
      zoom.setAttribute('viewBox', `${zx0} ${-zy1} ${zx1 - zx0} ${zy1 - zy0}`);
      zoom.setAttribute('aria-label', `Zoom on ${ts.name}: the ${top[1]} placements on it, with its POIs`);
      zoom.classList.add('zoom');
      const zf = Charts.figure(zoom, `Zoom on ${ts.name} (${top[1]} of ${placements.length} placements), each in its own session's frame of the surface.`);
      box.appendChild(zf);
    }
    // Where the crowd put things: counts per surface and item.
    const surfaces = [...new Set(placements.map((p) => p.surface))].sort();
    const rows = surfaces.map((s) => `<tr><th scope="row">${h(s)}</th>${itemNames.map((i) => `<td class="num">${placements.filter((p) => p.surface === s && p.item === i).length}</td>`).join('')}</tr>`);
    const t = SPAT.scrollBox(`<table class="data" id="surface-counts"><caption>Placements per surface and item</caption><thead><tr><th scope="col">Surface</th>${itemNames.map((i) => `<th scope="col" class="num">${h(i)}</th>`).join('')}</tr></thead><tbody>${rows.join('')}</tbody></table>`, 'Placements per surface and item');
    box.appendChild(t);
  }

  // ---- template -----------------------------------------------------------------------
  const hasTemplate = await has('/api/v1/tasks/{id}/template');
  let template = hasTemplate ? await apiOptional(`/api/v1/tasks/${id}/template`).catch(() => null) : null;
  const T = () => (template && template.template && typeof template.template === 'object' && !Array.isArray(template.template) ? template.template : template) || {};
  renderTemplate();
  trainControl();

  /** "Train now" for an admin (POST /api/v1/tasks/{id}/train with the tab's token): shows
   *  the job's state by polling GET /api/v1/jobs/{id} until the new version is live. */
  function trainControl() {
    const box = $('train');
    box.innerHTML = `<button type="button" id="train-now">Train now</button>
      <progress id="train-progress" max="3" value="0" hidden aria-label="Retrain progress"></progress>
      <span id="train-state" role="status" aria-live="polite"></span>`;
    const btn = $('train-now'), bar = $('train-progress'), say = (t) => { $('train-state').textContent = t; };
    const sync = () => {
      btn.disabled = !token();
      if (!token()) say('Enter an admin token above to retrain.');
      else if (/^Enter an admin token/.test($('train-state').textContent)) say('');
    };
    document.addEventListener('spat:token', sync);
    sync();
    btn.addEventListener('click', async () => {
      const before = template && template.version !== undefined ? Number(template.version) : 0;
      btn.disabled = true;
      bar.hidden = false;
      bar.value = 0;
      try {
        let job = (await api(`/api/v1/tasks/${id}/train`, { method: 'POST' })).data;
        const step = { pending: 1, running: 2, succeeded: 3, failed: 3 };
        for (;;) {
          bar.value = step[job.state] || 0;
          say(`Job ${job.id}: ${job.state}${job.attempts ? `, attempt ${job.attempts} of ${job.max_attempts}` : ''}${job.progress ? ` — ${job.progress}` : ''}${job.last_error ? ` (last error: ${job.last_error})` : ''}`);
          if (job.state === 'succeeded' || job.state === 'failed') break;
          await new Promise((r) => setTimeout(r, 400));
          job = (await api(`/api/v1/jobs/${job.id}`)).data;
        }
        if (job.state === 'failed') return;
        const r = job.result || {};
        const made = Number(r.version) || before + 1;
        if (r.up_to_date && made <= before) {
          say(`Job ${job.id} succeeded: already up to date, version ${made} covers every placement.`);
          return;
        }
        // Wait until the template endpoint serves the version the job made (or found).
        for (let i = 0; i < 50; i++) {
          const t = await apiOptional(`/api/v1/tasks/${id}/template`).catch(() => null);
          if (t && Number(t.version) >= made) {
            template = t;
            datasets = hasDatasets && !T().datasets ? await apiOptional(`/api/v1/tasks/${id}/template/datasets`).catch(() => null) : null;
            renderTemplate();
            renderDatasets();
            renderPlans();
            say(`Job ${job.id} succeeded: version ${t.version} is live (was ${before || 'none'}), trained on ${t.placements} placements.`);
            return;
          }
          await new Promise((res) => setTimeout(res, 300));
        }
        say(`Job ${job.id} succeeded, but the new version is not served yet.`);
      } catch (e) {
        say(e.status === 401 || e.status === 403 ? `The server refused the token (${e.message}).` : `Training failed: ${e.message}`);
      } finally {
        bar.hidden = true;
        btn.disabled = !token();
      }
    });
  }

  // The endpoint may wrap the trained template ({version, ..., template: {models, datasets}}).
  function models() {
    const t = T();
    const ms = t.models || (Array.isArray(template && template.template) ? template.template : []) || [];
    return ms.slice().sort((a, b) => (M.phi(a) ?? Infinity) - (M.phi(b) ?? Infinity) || (M.pi(a) ?? Infinity) - (M.pi(b) ?? Infinity));
  }

  function renderTemplate() {
    const box = $('template');
    box.innerHTML = '';
    if (!hasTemplate) {
      box.innerHTML = '<p class="notice" id="template-none">No template yet: this server version has no template endpoint (GET /api/v1/tasks/{id}/template).</p>';
      return;
    }
    if (!template) {
      box.innerHTML = '<p class="notice" id="template-none">Not trained yet: no template has been learned for this task.</p>';
      return;
    }
    const ms = models();
    const meta = [];
    if (template.version !== undefined) meta.push(`version ${h(template.version)}`);
    if (template.placements !== undefined) meta.push(`trained on ${h(template.placements)} placements`);
    const status = template.status || template.state || (template.job && (template.job.state || template.job.status));
    if (status) meta.push(h(status));
    const params = T().params || template.params || template;
    if (params.delta !== undefined) meta.push(`δ = ${num(params.delta, 2)}`);
    if (params.alpha !== undefined) meta.push(`α = ${num(params.alpha, 2)}`);
    if (T().total_placements !== undefined) meta.push(`|D| = ${T().total_placements}`);
    if (template.trained_at || template.created_at) meta.push(`trained ${h(SPAT.fmtTime(template.trained_at || template.created_at))}`);
    // Pins (store::Pin {item, reference_kind, reference_name}): a local preference per item.
    let pins = template.pins || template.pinned || template.pinned_hypothesis || [];
    if (!Array.isArray(pins)) pins = [pins];
    const pinText = (p) => (typeof p === 'object' ? `${p.item} | ${p.reference_name || (p.reference && p.reference.name) || p.reference} (${p.reference_kind || (p.reference && p.reference.kind) || ''})` : String(p));
    meta.push(pins.length ? `pinned hypothesis: ${pins.map((p) => h(pinText(p))).join('; ')}` : 'no pinned hypothesis');
    box.innerHTML = `<p>${meta.join(' · ') || ''} ${ms.length} models, ${ms.filter((m) => m.valid).length} valid (marked green), best first.</p>`;
    const rows = ms.map((m) => `<tr class="${m.valid ? 'valid' : ''}"><td>${h(m.item)}</td><td>${h(refLabel(m))}</td>
      <td class="num">${num(M.pi(m))}</td><td class="num">${num(M.psi(m))}</td><td class="num">${num(M.phi(m))}</td><td class="num">${M.k(m) ?? '—'}</td><td class="num">${M.n(m) ?? '—'}</td>
      <td>${m.valid ? '<span class="badge good">valid</span>' : 'no'}</td></tr>`);
    const t = SPAT.scrollBox(`<table class="data" id="models-table"><caption>Models of the template, sorted by Φ then π</caption><thead><tr><th scope="col">Item</th><th scope="col">Reference</th><th scope="col" class="num">π</th><th scope="col" class="num">ψ</th><th scope="col" class="num">Φ</th><th scope="col" class="num">K</th><th scope="col" class="num">n</th><th scope="col">Valid</th></tr></thead><tbody>${rows.join('')}</tbody></table>`, 'Models of the template');
    box.appendChild(t);
    drawTemplateFigures(box, ms);
  }

  /** Fig. 5.9: each item at its best valid model's mean, around its reference. Item
   *  references chain (fork | plate | chair); roots are a POI type or a surface. */
  function drawTemplateFigures(box, ms) {
    const best = new Map();
    for (const m of ms) if (m.valid && !best.has(m.item) && M.mean(m)) best.set(m.item, m);
    if (!best.size) {
      box.insertAdjacentHTML('beforeend', '<p class="notice">No valid model yet, so no template drawing.</p>');
      return;
    }
    const rootOf = (item, seen = new Set()) => {
      const m = best.get(item);
      if (!m) return null;
      if (M.refKind(m).toLowerCase().startsWith('item')) {
        if (seen.has(item)) return null;
        seen.add(item);
        return rootOf(M.refName(m), seen);
      }
      return `${M.refKind(m)}:${M.refName(m)}`;
    };
    const poseOf = (item, depth = 0) => {
      const m = best.get(item);
      const mean = M.mean(m);
      if (M.refKind(m).toLowerCase().startsWith('item') && depth < 10) return compose(poseOf(M.refName(m), depth + 1), mean);
      return mean;
    };
    const groups = new Map();
    for (const item of best.keys()) {
      const r = rootOf(item);
      if (!r) continue;
      if (!groups.has(r)) groups.set(r, []);
      groups.get(r).push(item);
    }
    const cards = document.createElement('div');
    cards.className = 'cards';
    for (const [root, items] of groups) {
      const [kind, name] = root.split(':');
      const pts = items.map((i) => ({ item: i, pose: poseOf(i) }));
      const isPoi = kind.toLowerCase().startsWith('poi');
      // The reference: a POI (a chair, 0.45 m square, as in the demo) or the surface origin.
      const refShape = isPoi ? [{ pose: { x: 0, y: 0, theta: 0 }, footprint: { width: 0.45, depth: 0.45 }, colour: '#9aa7b5', reference: true, label: name, title: `${name} (reference, at its origin)` }] : [];
      const shapes = refShape.concat(pts.map((p) => ({
        pose: p.pose, footprint: footprints.get(p.item) || { width: 0.1, depth: 0.1 }, colour: itemColour(p.item), label: p.item,
        title: `${p.item}: x ${num(p.pose.x, 2)} m, y ${num(p.pose.y, 2)} m, θ ${num((p.pose.theta * 180) / Math.PI, 0)}° in the ${name} frame`,
      })));
      const svg = Charts.scatter([], {
        id: 'template-' + name, label: `Template about ${name}: ${items.join(', ')}`, xLabel: `x in the ${name} frame (m)`, yLabel: 'y (m)', shapes,
        means: [{ x: 0, y: 0, label: `${name} (reference origin)` }],
        legend: pts.map((p) => ({ label: p.item, colour: itemColour(p.item) })), width: 420, height: 360,
      });
      if (isPoi) {
        // Fig. 5.9a: the template alone, the items relative to each other (origin: the
        // reference's frame, which is not drawn).
        const alone = Charts.scatter([], {
          id: 'template-standalone-' + name, label: `Template standalone: ${items.join(', ')}`, xLabel: 'x (m)', yLabel: 'y (m)', shapes: shapes.filter((x) => !x.reference),
          legend: pts.map((p) => ({ label: p.item, colour: itemColour(p.item) })), width: 420, height: 360,
        });
        const c0 = document.createElement('div');
        c0.className = 'card';
        c0.innerHTML = '<h3>Standalone</h3>';
        c0.appendChild(Charts.figure(alone, 'The template on its own: each item at its best valid model\'s mean, chained through item references.'));
        cards.appendChild(c0);
      }
      const card = document.createElement('div');
      card.className = 'card';
      card.innerHTML = `<h3>${isPoi ? 'About a ' : 'On '}${h(name)}</h3>`;
      card.appendChild(Charts.figure(svg, `Each item drawn at its best valid model's mean (position and turn), relative to ${name} (+ marks its origin), chained through item references (thesis Fig. 5.9).`));
      cards.appendChild(card);
    }
    box.appendChild(cards);
  }

  // ---- plans --------------------------------------------------------------------------
  const hasPlan = await has('/api/v1/tasks/{id}/plan');
  $('plan-form').addEventListener('submit', async (e) => {
    e.preventDefault();
    // α and δ re-weigh the stored models on the server (Φ and validity), then re-plan.
    if (template) {
      const q = `alpha=${encodeURIComponent($('alpha').value)}&delta=${encodeURIComponent($('delta').value)}`;
      try {
        template = (await api(`/api/v1/tasks/${id}/template?${q}`)).data;
        renderTemplate();
        renderDatasets();
      } catch (err) {
        $('plans').innerHTML = `<p class="notice">${h(err.message)}</p>`;
        return;
      }
    }
    renderPlans();
  });
  renderPlans();

  async function renderPlans() {
    const box = $('plans');
    if (!hasPlan) {
      box.innerHTML = '<p class="notice" id="plan-none">No plans yet: this server version has no plan endpoint (GET /api/v1/tasks/{id}/plan).</p>';
      $('plan-form').querySelector('button').disabled = true;
      return;
    }
    if (!template) {
      box.innerHTML = '<p class="notice" id="plan-none">Not trained yet: plans need a template.</p>';
      return;
    }
    const alpha = $('alpha').value, delta = $('delta').value;
    box.innerHTML = '<p class="muted">Computing…</p>';
    const cards = document.createElement('div');
    cards.className = 'cards';
    for (const strategy of ['optimal', 'greedy']) {
      const card = document.createElement('div');
      card.className = 'card';
      card.id = 'plan-' + strategy;
      try {
        const cfg = configs[Number(sel.value) || 0];
        const res = await api(`/api/v1/tasks/${id}/plan?strategy=${strategy}&alpha=${encodeURIComponent(alpha)}&delta=${encodeURIComponent(delta)}${cfg ? `&configuration_id=${cfg.id}` : ''}`);
        if (strategy === 'optimal' && Array.isArray(res.data.grounded) && cfg) grounded = { steps: res.data.grounded, cfg };
        const data = (res.data && res.data[strategy] && typeof res.data[strategy] === 'object' ? res.data[strategy] : res.data.plan && !Array.isArray(res.data.plan) ? res.data.plan : res.data) || {};
        const steps = data.steps || data.plan || data.order || [];
        const cost = data.cost ?? data.total_cost;
        card.innerHTML = `<h3>${strategy === 'optimal' ? 'Optimal (Alg. 4, by Φ)' : 'Greedy (Alg. 3, by π)'}</h3>
          <ol class="plan">${steps.map((s) => `<li class="step">${h(s.item)} | ${h(refLabel(s.model || s))}${s.pinned ? ' <span class="badge">pinned</span>' : ''}${M.phi(s.model || s) !== undefined ? ` — Φ ${num(M.phi(s.model || s))}` : ''}${M.pi(s.model || s) !== undefined ? `, π ${num(M.pi(s.model || s))}` : ''}</li>`).join('')}</ol>
          <p>${cost !== undefined ? `Total cost ${num(cost)}. ` : ''}${data.fallback || data.used_all_models ? '<strong>Valid models could not place every item; all models were used.</strong> ' : ''}${data.unplaced && data.unplaced.length ? `Unplaced: ${data.unplaced.map(h).join(', ')}. ` : ''}${data.note ? h(data.note) : ''}</p>`;
      } catch (e) {
        card.innerHTML = `<h3>${strategy}</h3><p class="notice">${h(e.message)}</p>`;
      }
      cards.appendChild(card);
    }
    box.innerHTML = '';
    box.appendChild(cards);
    if (grounded) box.appendChild(groundedFigure(grounded));
  }
  let grounded = null;

  /** The optimal plan in the chosen configuration: where the robot puts each item, numbered
   *  in execution order, around the surface the plan uses most. */
  function groundedFigure({ steps, cfg }) {
    const flat = flatten(cfg.layout);
    const placed = steps.filter((s) => s.pose);
    const fig = document.createElement('div');
    if (!placed.length) {
      fig.innerHTML = `<p class="notice">The plan's references are not in ${h(cfg.name)}.</p>`;
      return fig;
    }
    const xs = placed.map((s) => s.pose.x), ys = placed.map((s) => s.pose.y);
    const m = 0.9;
    const x0 = Math.min(...xs) - m, x1 = Math.max(...xs) + m, y0 = Math.min(...ys) - m, y1 = Math.max(...ys) + m;
    const svg = el('svg', { class: 'map-static zoom', id: 'plan-map', 'data-chart': 'plan-map', role: 'img', viewBox: `${x0} ${-y1} ${x1 - x0} ${y1 - y0}`,
      'aria-label': `The optimal plan in ${cfg.name}: ${placed.map((s, i) => `${i + 1}. ${s.item}`).join(', ')}` });
    drawLayout(svg, flat, { poiLabels: true, fontSize: 0.08 });
    const g = el('g', { class: 'marks' });
    steps.forEach((s, i) => {
      if (!s.pose) return;
      const it = drawItem(s.item, s.pose, footprints.get(s.item), 'mark', `${i + 1}. ${s.item} | ${M.refName(s)}${s.reference_instance ? ' (' + s.reference_instance + ')' : ''}`);
      it.style.setProperty('--c', itemColour(s.item));
      g.appendChild(it);
      g.appendChild(el('circle', { class: 'step-badge', cx: s.pose.x, cy: -s.pose.y, r: 0.045 }));
      g.appendChild(el('text', { class: 'step-num', x: s.pose.x, y: -s.pose.y, 'font-size': 0.06, 'text-anchor': 'middle', 'dominant-baseline': 'central' }, String(i + 1)));
    });
    svg.appendChild(g);
    const f = Charts.figure(svg, `Optimal plan grounded in ${cfg.name} (change it above): numbers give the order; each item at its model's mean, composed with its reference's pose in this configuration.`);
    f.id = 'plan-grounded';
    return f;
  }

  // ---- datasets -----------------------------------------------------------------------
  const hasDatasets = await has('/api/v1/tasks/{id}/template/datasets');
  let datasets = hasDatasets && template && !T().datasets ? await apiOptional(`/api/v1/tasks/${id}/template/datasets`).catch(() => null) : null;
  renderDatasets();

  function renderDatasets() {
    const box = $('datasets');
    box.innerHTML = '';
    const cards = document.createElement('div');
    cards.className = 'cards';
    const raw = datasets || (template ? T().datasets : null);
    const list = raw && (Array.isArray(raw) ? raw : raw.datasets);
    if (Array.isArray(list) && list.length) {
      box.insertAdjacentHTML('beforeend', `<p id="datasets-fitted">${list.length} datasets, best first. Points coloured by hard cluster; dashed ellipses: each cluster's 2-σ region in (x, y); solid: the chosen cluster; +: the chosen mean.</p>`);
      const ms = models();
      const dsOf = (d) => d.dataset || d;
      const modelOf = (d) => d.model || ms.find((m) => (m.key && m.key === dsOf(d).key) || (m.item === dsOf(d).item && M.refName(m) === M.refName(dsOf(d)) && M.refKind(m) === M.refKind(dsOf(d)))) || null;
      const rank = (d) => { const m = modelOf(d); return m ? (M.phi(m) ?? M.pi(m) ?? Infinity) : Infinity; };
      const sorted = list.slice().sort((a, b) => rank(a) - rank(b));
      for (const d of sorted) {
        const ds = dsOf(d);
        const m = modelOf(d);
        const pts = (ds.points || []).map((p) => (Array.isArray(p) ? { x: p[0], y: p[1] } : p.pose ? { x: p.pose.x, y: p.pose.y, title: `session ${p.session}${p.before ? ', placed before the reference' : ''}` } : { x: p.x, y: p.y }));
        const labels = d.labels || d.cluster_labels || [];
        const clusters = d.components || d.clusters || [];
        const chosen = m && m.cluster !== undefined ? m.cluster : d.chosen;
        const series = [];
        const k = Math.max(1, clusters.length, ...labels.map((l) => l + 1));
        for (let c = 0; c < k; c++) {
          const cp = pts.filter((_, i) => (labels.length ? labels[i] === c : c === 0));
          if (cp.length) series.push({ label: `cluster ${c + 1}${c === chosen ? ' (chosen)' : ''}`, colour: colour(c), points: cp });
        }
        const ellipses = clusters.map((c, i) => ({ mean: vecArr(c.mean), cov: c.covariance, colour: colour(i), chosen: i === chosen, title: `cluster ${i + 1}${d.cluster_pis && d.cluster_pis[i] !== null && d.cluster_pis[i] !== undefined ? `, π_c ${num(d.cluster_pis[i])}` : ''}` })).filter((e) => e.cov);
        const mean = m ? M.mean(m) : null;
        const name = `${ds.item} | ${M.refName(ds)}`;
        const svg = Charts.scatter(series, {
          id: `dataset-${ds.key || name}`, label: `D(${name}), ${pts.length} points`, xLabel: `x in the ${M.refName(ds)} frame (m)`, yLabel: 'y (m)', ellipses,
          means: mean ? [{ x: mean.x, y: mean.y, label: 'chosen mean' }] : [], legend: series.length > 1 ? series.map((x) => ({ label: x.label, colour: x.colour })) : null,
        });
        const card = document.createElement('div');
        card.className = 'card dataset' + (m && m.valid ? ' valid' : '');
        card.innerHTML = `<h3>D(${h(ds.item)} | ${h(refLabel(ds))}) ${m && m.valid ? '<span class="badge good">valid</span>' : m ? '<span class="badge">not valid</span>' : '<span class="badge none">no model</span>'}</h3>
          <p>π ${num(m && M.pi(m))} · ψ ${num(m && M.psi(m))} · Φ ${num(m && M.phi(m))} · K ${(m && M.k(m)) ?? clusters.length} · n ${(m && M.n(m)) ?? pts.length}</p>`;
        card.appendChild(Charts.figure(svg));
        cards.appendChild(card);
      }
      box.appendChild(cards);
      return;
    }
    // Not trained: the surface datasets D(item | surface) straight from the placements.
    box.insertAdjacentHTML('beforeend', `<p class="notice" id="datasets-raw">${template ? 'The server gives no dataset view; ' : 'Not trained yet; '}showing the raw surface datasets D(item | surface) from the placements (no clusters).</p>`);
    const groups = new Map();
    for (const p of placements) {
      const key = `${p.item}\u0000${p.surface}`;
      if (!groups.has(key)) groups.set(key, []);
      groups.get(key).push(p);
    }
    const flat = configs.length ? flatten(configs[0].layout) : { surfaces: [] };
    const minPoints = DELTA_PRUNE * placements.length;
    const sorted = [...groups.entries()].sort((a, b) => b[1].length - a[1].length);
    const kept = sorted.filter(([, ps]) => ps.length >= minPoints);
    const pruned = sorted.filter(([, ps]) => ps.length < minPoints);
    for (const [key, ps] of kept) {
      const [item, surface] = key.split('\u0000');
      const s = flat.surfaces.find((x) => x.name === surface);
      const extent = s ? { x0: -s.footprint.width / 2, y0: -s.footprint.depth / 2, x1: s.footprint.width / 2, y1: s.footprint.depth / 2 } : null;
      const svg = Charts.scatter([{ label: item, colour: itemColour(item), points: ps.map((p) => ({ x: p.pose.x, y: p.pose.y, title: `session ${p.session_id}, θ ${num((p.pose.theta * 180) / Math.PI, 0)}°` })) }], {
        id: `raw-${item}-${surface}`, label: `D(${item} | ${surface}), ${ps.length} points`, xLabel: `x on ${surface} (m)`, yLabel: 'y (m)', extent,
      });
      const card = document.createElement('div');
      card.className = 'card dataset';
      card.innerHTML = `<h3>D(${h(item)} | ${h(surface)})</h3><p>n ${ps.length} (${Math.round((100 * ps.length) / Math.max(1, placements.length))} % of the task's placements)</p>`;
      card.appendChild(Charts.figure(svg, `Shaded: the footprint of ${surface} in ${configs[0] ? configs[0].name : 'the first configuration'} (it can differ between configurations); axes in metres in the surface frame.`));
      cards.appendChild(card);
    }
    box.appendChild(cards);
    if (pruned.length) {
      box.insertAdjacentHTML('beforeend', `<p class="muted" id="datasets-pruned">Pruned (fewer than δ_prune · |D| = ${DELTA_PRUNE} × ${placements.length} = ${minPoints.toFixed(1)} points, thesis §5.3.2): ${pruned.map(([k, ps]) => `${h(k.replace('\u0000', ' | '))} (${ps.length})`).join(', ')}.</p>`);
    }
  }

  function vecArr(v) {
    if (Array.isArray(v)) return [v[0], v[1]];
    return [v.x, v.y];
  }

  // Live: each new template version arrives on the task's stream
  // (GET /api/v1/tasks/{id}/template/events), whichever node trained it; the page fetches
  // that version and redraws the template, plans and datasets without polling or reload.
  if (hasTemplate) {
    let latest = template && template.version !== undefined ? Number(template.version) : 0;
    follow(`/api/v1/tasks/${id}/template/events`, async (event, data) => {
      if (event !== 'version' || Number(data.version) <= latest) return;
      latest = Number(data.version);
      try {
        const [t, fresh] = await Promise.all([
          apiOptional(`/api/v1/tasks/${id}/template`),
          api(`/api/v1/tasks/${id}`).then((r) => r.data),
        ]);
        if (!t || Number(t.version) < latest) return;
        template = t;
        task = fresh;
        datasets = hasDatasets && !T().datasets ? await apiOptional(`/api/v1/tasks/${id}/template/datasets`).catch(() => null) : null;
        summary();
        renderTemplate();
        renderDatasets();
        renderPlans();
      } catch (_) { /* the next version event or a reload retries */ }
    }, liveBadge($('live')));
  }
})();
