// The crowd page (thesis §5.3.1, Fig. 4.2b, 5.1): one user places the items of a task in
// the world configuration the server assigned. Shows only this user's own placements.
// The map's view maths, label layout and gestures live in crowd-map.js.
import { bindKeys, bindMap, labelsOf, layoutMap, makeZoom, trackInput } from '/static/crowd-map.js';

(() => {
  const { api, apiAll, ApiError, el, flatten, bounds, drawLayout, drawItem, relative, compose, wrap, colour } = SPAT;
  const $ = (id) => document.getElementById(id);
  const STEP = Math.PI / 12; // 15° per key press
  const NUDGE = 0.02; // metres per arrow key (×5 with Shift)
  // What to do next with an item chosen, in the words of the input in use.
  const HOW = {
    pointer: 'point at a surface (it turns green) and click, or drag the item from the list onto it.',
    touch: 'tap a surface, or drag the item from the list onto one: the surface under your finger turns green.',
    keyboard: 'pick a surface in the list and press Put it there.',
  };
  const inputMode = trackInput(() => {});

  const st = {
    taskId: null,
    sessionId: null,
    token: null,
    task: null,
    flat: null,
    footprints: new Map(), // item name → footprint
    required: [], // [{item, count}]
    placements: [], // [{item, surface, pose, seq, status: 'saved' | 'queued'}]
    nextSeq: 0,
    selected: null, // item name
    pending: null, // {item, surface, pose (surface frame)}
    hover: null, // surface name under the pointer
    completion: null,
    view: null, // {x, y, w, h} SVG viewBox (world x, −y)
    home: null,
  };

  // ---- persistence in localStorage (session id + token + unsent placements) --------------
  const key = () => `spat.crowd.task.${st.taskId}`;
  function save() {
    const outbox = st.placements.filter((p) => p.status === 'queued').map(({ item, surface, pose, seq }) => ({ item, surface, pose, seq }));
    localStorage.setItem(key(), JSON.stringify({ sessionId: st.sessionId, token: st.token, nextSeq: st.nextSeq, outbox, completion: st.completion }));
  }
  function load() {
    try { return JSON.parse(localStorage.getItem(key()) || 'null'); } catch (_) { return null; }
  }

  // ---- status line -------------------------------------------------------------------
  function setStatus(text, kind) {
    const s = $('status');
    s.textContent = text;
    s.className = 'status' + (kind ? ' ' + kind : '');
  }
  function fatal(text) {
    const f = $('fatal');
    f.textContent = text;
    f.hidden = false;
  }

  // ---- start / resume ----------------------------------------------------------------
  async function main() {
    const params = new URLSearchParams(location.search);
    const t = params.get('task');
    if (!t) return chooser();
    try {
      st.taskId = await resolveTask(t);
    } catch (e) {
      return fatal(`Cannot open task “${t}”: ${e.message}`);
    }
    if (st.taskId === null) return fatal(`There is no task “${t}”.`);
    await loadFootprints();
    await startOrResume();
  }

  async function resolveTask(t) {
    if (/^\d+$/.test(t)) return Number(t);
    const tasks = await apiAll('/api/v1/tasks');
    const hit = tasks.find((x) => x.name === t);
    return hit ? hit.id : null;
  }

  async function loadFootprints() {
    try {
      for (const it of await apiAll('/api/v1/items')) st.footprints.set(it.name, it.footprint);
    } catch (_) {
      // Drawing falls back to a default size.
    }
  }

  async function chooser() {
    $('chooser').hidden = false;
    document.title = 'SPAT — choose a task';
    const ul = $('task-list');
    try {
      const tasks = await apiAll('/api/v1/tasks');
      if (!tasks.length) ul.innerHTML = '<li>No tasks yet.</li>';
      for (const t of tasks) {
        const li = document.createElement('li');
        const a = document.createElement('a');
        a.href = `/crowd?task=${t.id}`;
        a.textContent = t.name;
        li.appendChild(a);
        if (t.description) {
          const p = document.createElement('p');
          p.textContent = t.description;
          li.appendChild(p);
        }
        ul.appendChild(li);
      }
    } catch (e) {
      fatal('Cannot list the tasks: ' + e.message);
    }
  }

  async function startOrResume() {
    const saved = load();
    if (saved && saved.sessionId && saved.token) {
      st.sessionId = saved.sessionId;
      st.token = saved.token;
      try {
        const { data } = await api(`/api/v1/sessions/${st.sessionId}`, { token: st.token });
        resume(data, saved);
        return;
      } catch (e) {
        if (!(e instanceof ApiError)) {
          setStatus('No connection to the server; retrying…', 'warn');
          setTimeout(startOrResume, 2000);
          return;
        }
        // The session is gone or the token is stale: start afresh.
        localStorage.removeItem(key());
      }
    }
    await start();
  }

  async function start() {
    try {
      const { data } = await api(`/api/v1/tasks/${st.taskId}/sessions`, { method: 'POST' });
      st.sessionId = data.session.id;
      st.token = data.token;
      st.placements = [];
      st.nextSeq = 0;
      st.completion = null;
      save();
      setup(data.task, data.configuration, data.items);
      setStatus('Session started. Choose an item to place.');
    } catch (e) {
      if (!(e instanceof ApiError)) {
        setStatus('No connection to the server; retrying…', 'warn');
        setTimeout(start, 2000);
        return;
      }
      fatal('Cannot start a session: ' + e.message);
    }
  }

  function resume(view, saved) {
    const stored = view.placements.map((p) => ({ item: p.item, surface: p.surface, pose: p.pose, seq: p.seq, status: 'saved' }));
    const have = new Set(stored.map((p) => p.seq));
    const queued = (saved.outbox || []).filter((p) => !have.has(p.seq)).map((p) => Object.assign({}, p, { status: 'queued' }));
    st.placements = stored.concat(queued).sort((a, b) => a.seq - b.seq);
    st.nextSeq = Math.max(view.next_seq, saved.nextSeq || 0, ...st.placements.map((p) => p.seq + 1));
    st.completion = view.session.completion_code
      ? { completion_code: view.session.completion_code, completed_at: view.session.completed_at }
      : null;
    save();
    setup(view.task, view.configuration, view.task.items);
    setStatus(`Session resumed: ${stored.length} placement${stored.length === 1 ? '' : 's'} saved.`);
    if (queued.length) flush();
    else maybeComplete();
  }

  // ---- drawing -----------------------------------------------------------------------
  let svg, dyn, polys;

  function setup(task, configuration, items) {
    st.task = task;
    st.required = items.map((i) => ({ item: i.item, count: i.count }));
    st.flat = flatten(configuration.layout);
    $('session').hidden = false;
    $('task-name').textContent = task.name;
    $('task-desc').textContent = task.description || '';
    document.title = `SPAT — ${task.name}`;

    svg = $('map');
    svg.innerHTML = '';
    const defs = el('defs');
    svg.appendChild(defs);
    const stat = el('g', { class: 'layout' });
    svg.appendChild(stat);
    polys = drawLayout(stat, st.flat);
    st.labels = labelsOf(stat, st.flat, polys);
    dyn = el('g', { class: 'dynamic' });
    svg.appendChild(dyn);

    const b = bounds(st.flat);
    const m = 0.3;
    st.home = { x: b.x0 - m, y: -b.y1 - m, w: b.x1 - b.x0 + 2 * m, h: b.y1 - b.y0 + 2 * m };
    st.view = Object.assign({}, st.home);
    svg.setAttribute('preserveAspectRatio', 'xMidYMid meet');
    applyView();

    const sel = $('surface-select');
    sel.innerHTML = '';
    for (const s of st.flat.surfaces) {
      const o = document.createElement('option');
      o.value = s.name;
      o.textContent = `${s.name} (${s.room})`;
      sel.appendChild(o);
    }
    bindInput();
    render();
    if (!setup.resizeBound) {
      setup.resizeBound = true;
      window.addEventListener('resize', applyView);
    }
  }

  function applyView() {
    const v = st.view;
    svg.setAttribute('viewBox', `${v.x} ${v.y} ${v.w} ${v.h}`);
    // Metres per screen pixel (viewBox "meet"): keeps label sizes readable; POI names appear
    // once zoomed in far enough to read them.
    const r = svg.getBoundingClientRect();
    const k = r.width > 0 && r.height > 0 ? Math.max(v.w / r.width, v.h / r.height) : 0.01;
    svg.style.setProperty('--k', String(k));
    svg.classList.toggle('near', k < 0.016);
    const handleChanged = st.pending && st.k !== k;
    st.k = k;
    if (handleChanged) render(); // the turn handle keeps its screen size
    else {
      placePendingPanel();
      relayout();
    }
  }

  function itemIndex(name) {
    const i = st.required.findIndex((r) => r.item === name);
    return i < 0 ? 0 : i;
  }

  function remaining() {
    const used = new Map();
    for (const p of st.placements) used.set(p.item, (used.get(p.item) || 0) + 1);
    if (st.pending) used.set(st.pending.item, (used.get(st.pending.item) || 0) + 1);
    return st.required.map((r) => ({ item: r.item, count: Math.max(0, r.count - (used.get(r.item) || 0)) }));
  }

  function surfaceOf(name) { return st.flat.surfaces.find((s) => s.name === name); }

  function render() {
    // Placed items and the pending one.
    dyn.innerHTML = '';
    for (const p of st.placements) {
      const s = surfaceOf(p.surface);
      if (!s) continue;
      const g = drawItem(p.item, compose(s.pose, p.pose), st.footprints.get(p.item), 'placed ' + p.status, `${p.item} on ${p.surface}`);
      g.style.setProperty('--c', colour(itemIndex(p.item)));
      dyn.appendChild(g);
      dyn.appendChild(itemLabel(p.item, compose(s.pose, p.pose)));
    }
    if (st.pending) {
      const s = surfaceOf(st.pending.surface);
      const wp = compose(s.pose, st.pending.pose);
      const g = drawItem(st.pending.item, wp, st.footprints.get(st.pending.item), 'pending', `${st.pending.item} (not confirmed)`);
      g.style.setProperty('--c', colour(itemIndex(st.pending.item)));
      dyn.appendChild(g);
      const lab = itemLabel(st.pending.item, wp);
      lab.dataset.pending = '1';
      dyn.appendChild(lab);
      const fp = st.footprints.get(st.pending.item) || { width: 0.12, depth: 0.12 };
      // The turn handle stays a finger-sized target (≥ 24 px across, WCAG 2.5.8) at every
      // zoom, clear of the item.
      const k = st.k || 0.01;
      const hr = Math.max(0.06, 13 * k);
      const r = Math.max(fp.width, fp.depth) / 2 + Math.max(0.12, hr + 12 * k);
      const hx = wp.x + r * Math.cos(wp.theta), hy = wp.y + r * Math.sin(wp.theta);
      dyn.appendChild(el('line', { class: 'rot-arm', x1: wp.x, y1: -wp.y, x2: hx, y2: -hy }));
      dyn.appendChild(el('circle', { class: 'rot-handle', id: 'rot-handle', cx: hx, cy: -hy, r: hr }, el('title', {}, 'Drag to turn')));
    }
    placePendingPanel();
    // Surface highlighting: green under the pointer or finger (thesis §5.3.1).
    for (const [name, poly] of polys) {
      poly.classList.toggle('allowed', !!(st.hover === name && (st.selected || st.pending)));
      poly.classList.toggle('target', !!(st.pending && st.pending.surface === name));
    }
    renderPanel();
    relayout();
  }

  /** The surface under the pointer (or null): it turns green while an item is chosen. */
  function setHover(name) {
    if (name === st.hover) return;
    st.hover = name;
    for (const [n, poly] of polys) poly.classList.toggle('allowed', !!(n === name && (st.selected || st.pending)));
  }

  /** Labels: none overlaps another or is cut off by the map's edge, its tools or the turn
   *  handle. */
  function relayout() {
    if (svg && st.labels) layoutMap(svg, st, dyn, [document.querySelector('.map-tools'), $('pending'), document.getElementById('rot-handle')]);
  }

  /** A faint preview of the chosen item under the mouse, where a click would put it. */
  function ghost(g) {
    const old = document.getElementById('ghost');
    if (old) old.remove();
    if (!g) return;
    const it = drawItem(g.item, g.pose, st.footprints.get(g.item), 'ghost');
    it.id = 'ghost';
    it.style.setProperty('--c', colour(itemIndex(g.item)));
    dyn.appendChild(it);
  }

  /** The confirm panel overlays the map: at the bottom, or at the top when the item being
   *  placed sits in the lower part of the map, so the panel never hides it. */
  function placePendingPanel() {
    const panel = $('pending');
    if (!st.pending) return;
    const s = surfaceOf(st.pending.surface);
    const wp = compose(s.pose, st.pending.pose);
    const ctm = svg.getScreenCTM();
    if (!ctm) return;
    const pt = svg.createSVGPoint();
    pt.x = wp.x;
    pt.y = -wp.y;
    const q = pt.matrixTransform(ctm);
    const r = svg.getBoundingClientRect();
    const lower = q.y - r.top > r.height * 0.55;
    if (panel.classList.contains('at-top') !== lower) panel.classList.toggle('at-top', lower);
  }

  function itemLabel(name, wp) {
    return el('text', { class: 'item-label', x: wp.x, y: -wp.y - 0.09, 'font-size': 0.09, 'text-anchor': 'middle', 'aria-hidden': 'true' }, name);
  }

  function renderPanel() {
    const rem = remaining();
    const box = $('item-buttons');
    const ae = document.activeElement;
    const focused = ae && ae.classList && ae.classList.contains('item-btn') ? ae.dataset.item : null;
    box.innerHTML = '';
    let left = 0;
    for (const r of rem) {
      left += r.count;
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'item-btn';
      b.dataset.item = r.item;
      b.setAttribute('aria-pressed', String(st.selected === r.item));
      b.disabled = r.count === 0 || !!st.completion;
      b.style.setProperty('--c', colour(itemIndex(r.item)));
      b.innerHTML = `<span class="swatch" aria-hidden="true"></span><span class="name"></span> <span class="count"></span>`;
      b.querySelector('.name').textContent = r.item;
      b.querySelector('.count').textContent = String(r.count);
      b.setAttribute('aria-label', `${r.item}, ${r.count} left to place`);
      b.addEventListener('click', () => selectItem(r.item));
      box.appendChild(b);
      if (focused === r.item && !b.disabled) b.focus();
    }
    $('all-placed').hidden = left > 0 || !!st.pending;
    $('kbd-place').hidden = !!st.completion;
    $('put-here').disabled = !st.selected && !st.pending;
    const pend = $('pending');
    pend.hidden = !st.pending;
    if (st.pending) {
      const deg = Math.round((st.pending.pose.theta * 180) / Math.PI);
      const m = (v) => (Math.abs(v) < 0.005 ? 0 : v).toFixed(2);
      $('pending-text').textContent = `${st.pending.item} on ${st.pending.surface} (x ${m(st.pending.pose.x)} m, y ${m(st.pending.pose.y)} m), turned ${deg === 0 ? 0 : deg}°.`;
    }
    const ol = $('placed-list');
    ol.innerHTML = '';
    for (const p of st.placements) {
      const li = document.createElement('li');
      li.dataset.seq = p.seq;
      li.className = p.status;
      li.textContent = `${p.item} on ${p.surface}${p.status === 'queued' ? ' — waiting to be sent' : ' — saved'}`;
      ol.appendChild(li);
    }
    const done = $('done');
    done.hidden = !st.completion;
    if (st.completion) $('completion-code').textContent = st.completion.completion_code;
    $('copy-code').hidden = !st.completion;
  }

  // ---- interaction -------------------------------------------------------------------
  function selectItem(name) {
    if (st.completion) return;
    if (st.pending) st.pending = null; // switching items drops the unconfirmed one
    st.selected = st.selected === name ? null : name;
    render();
    if (st.selected) setStatus(`${name} chosen: ${HOW[inputMode()] || HOW.pointer}`);
  }

  function toWorld(evt) {
    const pt = svg.createSVGPoint();
    pt.x = evt.clientX;
    pt.y = evt.clientY;
    const p = pt.matrixTransform(svg.getScreenCTM().inverse());
    return { x: p.x, y: -p.y };
  }

  /** The surface under a world point, with the point in its frame. */
  function hit(w) {
    for (let i = st.flat.surfaces.length - 1; i >= 0; i--) {
      const s = st.flat.surfaces[i];
      const local = relative(s.pose, { x: w.x, y: w.y, theta: 0 });
      if (Math.abs(local.x) <= s.footprint.width / 2 && Math.abs(local.y) <= s.footprint.depth / 2) return { surface: s, local };
    }
    return null;
  }

  function placeAt(surfaceName, local) {
    const item = st.pending ? st.pending.item : st.selected;
    if (!item) return;
    const theta = st.pending ? st.pending.pose.theta : 0;
    st.pending = { item, surface: surfaceName, pose: { x: local.x, y: local.y, theta } };
    st.selected = null;
    render();
    setStatus(`${item} put on ${surfaceName}. Turn it if you like, then confirm.`);
  }

  function clampPending() {
    const s = surfaceOf(st.pending.surface);
    const w = s.footprint.width / 2, d = s.footprint.depth / 2;
    const p = st.pending.pose;
    p.x = Math.max(-w, Math.min(w, p.x));
    p.y = Math.max(-d, Math.min(d, p.y));
    p.theta = wrap(p.theta);
  }

  function rotate(delta) {
    if (!st.pending) return;
    st.pending.pose.theta = wrap(st.pending.pose.theta + delta);
    render();
  }

  function nudge(dx, dy) {
    // Arrow keys move in screen directions (world x / y), converted to the surface frame.
    if (!st.pending) return;
    const s = surfaceOf(st.pending.surface);
    const c = Math.cos(s.pose.theta), sn = Math.sin(s.pose.theta);
    st.pending.pose.x += c * dx + sn * dy;
    st.pending.pose.y += -sn * dx + c * dy;
    clampPending();
    render();
  }

  function cancel() {
    if (!st.pending) return;
    const item = st.pending.item;
    st.pending = null;
    st.selected = item;
    render();
    setStatus(`${item} not placed. Choose a surface again, or another item.`);
  }

  function confirm() {
    if (!st.pending) return;
    const p = st.pending;
    // Round to µm and keep strictly inside the footprint, so rounding never puts a point on
    // the far side of an edge the server checks.
    const fp = surfaceOf(p.surface).footprint;
    const inside = (v, half) => Math.max(-half + 1e-6, Math.min(half - 1e-6, round(v)));
    const placement = { item: p.item, surface: p.surface, pose: { x: inside(p.pose.x, fp.width / 2), y: inside(p.pose.y, fp.depth / 2), theta: round(wrap(p.pose.theta)) }, seq: st.nextSeq, status: 'queued' };
    st.nextSeq += 1;
    st.placements.push(placement);
    st.pending = null;
    // Keep the same item chosen while more of it are to place.
    const left = remaining().find((r) => r.item === p.item);
    st.selected = left && left.count > 0 ? p.item : null;
    save();
    render();
    flush();
    const next = (st.selected && document.querySelector(`.item-btn[data-item="${CSS.escape(st.selected)}"]`)) || document.querySelector('.item-btn:not([disabled])');
    if (next && !next.disabled) next.focus();
  }

  const round = (v) => Math.round(v * 1e6) / 1e6;

  // ---- sending: a queue in localStorage, retried with the same seq ------------------------
  let flushing = false;
  let retryTimer = null;
  let backoff = 1000;

  async function flush() {
    if (flushing) return;
    flushing = true;
    let refused = false;
    try {
      for (;;) {
        const p = st.placements.find((x) => x.status === 'queued');
        if (!p) break;
        try {
          const res = await api(`/api/v1/sessions/${st.sessionId}/placements`, { method: 'POST', token: st.token, body: { item: p.item, surface: p.surface, pose: p.pose, seq: p.seq } });
          if (res.status === 200 && res.data && (res.data.item !== p.item || res.data.surface !== p.surface)) {
            // The seq was taken by another placement (the session is open in another tab):
            // adopt the server's placements and send ours again under a fresh seq.
            await adoptServer();
            p.seq = st.nextSeq++;
            save();
            continue;
          }
          p.status = 'saved';
          backoff = 1000;
          save();
          render();
        } catch (e) {
          if (e instanceof ApiError && [401, 403, 404].includes(e.status)) {
            // The session itself is gone (or its token): nothing more can be stored in it.
            localStorage.removeItem(key());
            setStatus('This session can no longer be saved to (it expired or was removed). Please start a new one.', 'error');
            $('done').hidden = true;
            fatal('Session lost: reload the page to start a new demonstration.');
            return;
          }
          if (e instanceof ApiError && e.status >= 400 && e.status < 500 && ![408, 429].includes(e.status)) {
            st.placements.splice(st.placements.indexOf(p), 1);
            save();
            render();
            setStatus(`The server refused ${p.item} on ${p.surface}: ${e.message}. Please place it again.`, 'error');
            refused = true;
            continue;
          }
          const waiting = st.placements.filter((x) => x.status === 'queued').length;
          setStatus(`Connection problem: ${waiting} placement${waiting === 1 ? '' : 's'} waiting, retrying in ${Math.round(backoff / 1000)} s. Nothing is lost.`, 'warn');
          clearTimeout(retryTimer);
          retryTimer = setTimeout(flush, backoff);
          backoff = Math.min(backoff * 2, 10000);
          return;
        }
      }
    } finally {
      flushing = false;
    }
    const rem = remaining().reduce((a, r) => a + r.count, 0);
    if (!refused) setStatus(rem ? `All placements saved. ${rem} item${rem === 1 ? '' : 's'} left.` : 'All placements saved.', 'ok');
    maybeComplete();
  }

  /** Merges the server's placements of this session into ours (used on a seq clash). */
  async function adoptServer() {
    const { data } = await api(`/api/v1/sessions/${st.sessionId}`, { token: st.token });
    const mine = new Set(st.placements.filter((x) => x.status === 'saved').map((x) => x.seq));
    for (const q of data.placements) {
      if (!mine.has(q.seq)) st.placements.push({ item: q.item, surface: q.surface, pose: q.pose, seq: q.seq, status: 'saved' });
    }
    st.placements.sort((a, b) => a.seq - b.seq);
    st.nextSeq = Math.max(st.nextSeq, data.next_seq, ...st.placements.map((x) => x.seq + 1));
  }

  async function maybeComplete() {
    if (st.completion || st.pending) return;
    if (st.placements.some((p) => p.status === 'queued')) return;
    if (remaining().some((r) => r.count > 0)) return;
    try {
      const { data } = await api(`/api/v1/sessions/${st.sessionId}/complete`, { method: 'POST', token: st.token });
      st.completion = data;
      save();
      render();
      setStatus('Session complete. Thank you!', 'ok');
      $('completion-code').focus();
    } catch (e) {
      if (e instanceof ApiError && e.status === 409) {
        // The server counts differently (e.g. a rejected placement): re-read the session.
        const { data } = await api(`/api/v1/sessions/${st.sessionId}`, { token: st.token });
        resume(data, load() || {});
        return;
      }
      setStatus('Could not finish the session yet; retrying…', 'warn');
      setTimeout(maybeComplete, 2000);
    }
  }

  // ---- pointer, wheel, touch, keys -----------------------------------------------------
  let bound = false;
  function bindInput() {
    if (bound) return;
    bound = true;
    bindMap({
      svg, st, hit, toWorld, placeAt, render, setStatus, ghost, setHover, applyView, zoomAbout, zoomCentre, clampWidth, compose, relative, wrap, clampPending,
      surfacePose: (name) => surfaceOf(name).pose, colourOf: (item) => colour(itemIndex(item)), tray: $('item-buttons'),
    });

    $('zoom-in').addEventListener('click', () => zoomAbout(st.view, 0.5, centre()));
    $('zoom-out').addEventListener('click', () => zoomAbout(st.view, 2, centre()));
    $('zoom-fit').addEventListener('click', () => { st.view = Object.assign({}, st.home); applyView(); });
    $('rot-left').addEventListener('click', () => rotate(STEP));
    $('rot-right').addEventListener('click', () => rotate(-STEP));
    $('confirm').addEventListener('click', confirm);
    $('cancel').addEventListener('click', cancel);
    $('put-here').addEventListener('click', () => {
      const name = $('surface-select').value;
      if (!name) return;
      placeAt(name, { x: 0, y: 0 });
      $('confirm').focus();
    });
    $('new-session').addEventListener('click', async () => {
      localStorage.removeItem(key());
      st.selected = null;
      st.pending = null;
      await start();
    });
    $('copy-code').addEventListener('click', copyCode);
    window.addEventListener('online', () => { backoff = 1000; flush(); });

    bindKeys({ svg, st, render, applyView, zoomAbout, centre, rotate, nudge, cancel, confirm, step: STEP, nudgeStep: NUDGE });
  }

  /** Copies the completion code to the clipboard (or selects it where that is refused). */
  async function copyCode() {
    const code = $('completion-code').textContent;
    const said = $('copy-said');
    try {
      await navigator.clipboard.writeText(code);
      said.textContent = 'Copied.';
    } catch (_) {
      const r = document.createRange();
      r.selectNodeContents($('completion-code'));
      const sel = window.getSelection();
      sel.removeAllRanges();
      sel.addRange(r);
      said.textContent = 'Selected: copy it with your device’s copy command.';
    }
  }

  // Zooming and the view's centre (crowd-map.js).
  const { centre, clampWidth, zoomAbout, zoomCentre } = makeZoom(() => svg, st, () => applyView());

  main().catch((e) => fatal('Unexpected error: ' + e.message));
})();
