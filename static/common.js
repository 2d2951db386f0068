// Shared helpers of the SPAT pages: API calls, pose algebra (thesis §4.2), SVG drawing of a
// world configuration. Plain browser JavaScript, no library, no build step.
'use strict';

const SPAT = (() => {
  const SVG_NS = 'http://www.w3.org/2000/svg';

  // ---- HTTP ---------------------------------------------------------------------------
  class ApiError extends Error {
    constructor(status, problem, message) {
      super(message);
      this.status = status;
      this.problem = problem;
    }
  }

  /** fetch JSON; throws ApiError on a non-2xx status (problem+json detail as message) and
   *  TypeError when the network is down. */
  async function api(path, opts = {}) {
    const headers = Object.assign({ Accept: 'application/json' }, opts.headers || {});
    const init = { method: opts.method || 'GET', headers, cache: 'no-store' };
    // An explicit token (the crowd session's) wins; else the page's default one (the
    // dashboards' admin token from static/auth.js), if any.
    const token = opts.token !== undefined ? opts.token : defaultToken();
    if (token) headers.Authorization = 'Bearer ' + token;
    if (opts.body !== undefined) {
      headers['Content-Type'] = 'application/json';
      init.body = JSON.stringify(opts.body);
    }
    const res = await fetch(path, init);
    const text = await res.text();
    let data = null;
    if (text) {
      try { data = JSON.parse(text); } catch (_) { data = text; }
    }
    if (!res.ok) {
      if (res.status === 401 || res.status === 403) {
        document.dispatchEvent(new CustomEvent('spat:denied', { detail: { path, status: res.status, sent: !!token } }));
      }
      const detail = data && typeof data === 'object' ? (data.detail || data.title) : null;
      throw new ApiError(res.status, data, detail || ('HTTP ' + res.status));
    }
    return { status: res.status, data };
  }

  let defaultToken = () => null;
  /** Sets where api() takes a bearer token from when a call gives none. */
  function authorize(get) { defaultToken = get; }

  /** GET that returns null on 404 / 405 / 501 (an endpoint not built yet, or no data). */
  async function apiOptional(path) {
    try {
      return (await api(path)).data;
    } catch (e) {
      if (e instanceof ApiError && [404, 405, 409, 501].includes(e.status)) return null;
      throw e;
    }
  }

  /** All rows of a paged list endpoint ({items,total,offset,limit}). */
  async function apiAll(path) {
    const out = [];
    const sep = path.includes('?') ? '&' : '?';
    for (let offset = 0; ; ) {
      const { data } = await api(`${path}${sep}offset=${offset}&limit=500`);
      const rows = Array.isArray(data) ? data : data.items;
      out.push(...rows);
      if (Array.isArray(data) || rows.length === 0 || out.length >= data.total) break;
      offset = out.length;
    }
    return out;
  }

  /** The server's OpenAPI paths, fetched once: pages use them to show only the views whose
   *  endpoints exist (the template, plan and search endpoints arrive in later versions). */
  let openapiPaths = null;
  async function has(pathTemplate) {
    if (!openapiPaths) {
      try {
        openapiPaths = (await api('/openapi.json')).data.paths || {};
      } catch (_) {
        openapiPaths = {};
      }
    }
    return Object.prototype.hasOwnProperty.call(openapiPaths, pathTemplate);
  }

  // ---- poses (x, y, theta): T = [[c, -s, x], [s, c, y], [0, 0, 1]] -----------------------
  function wrap(a) {
    let r = Math.atan2(Math.sin(a), Math.cos(a));
    if (r <= -Math.PI) r += 2 * Math.PI;
    return r;
  }
  function compose(a, b) {
    const c = Math.cos(a.theta), s = Math.sin(a.theta);
    return { x: a.x + c * b.x - s * b.y, y: a.y + s * b.x + c * b.y, theta: wrap(a.theta + b.theta) };
  }
  function inverse(a) {
    const c = Math.cos(a.theta), s = Math.sin(a.theta);
    return { x: -(c * a.x + s * a.y), y: -(-s * a.x + c * a.y), theta: wrap(-a.theta) };
  }
  /** Pose of b relative to a: T_a⁻¹ · T_b. */
  function relative(a, b) { return compose(inverse(a), b); }

  /** Corners (world frame) of a footprint centred on `pose`. */
  function corners(pose, fp) {
    const w = fp.width / 2, d = fp.depth / 2;
    return [[-w, -d], [w, -d], [w, d], [-w, d]].map(([x, y]) => compose(pose, { x, y, theta: 0 }));
  }

  /** Flattens a layout into world-frame rooms, surfaces and POIs. */
  function flatten(layout) {
    const rooms = [], surfaces = [], pois = [];
    for (const r of layout.rooms || []) {
      const rp = r.position;
      rooms.push({ name: r.name, pose: rp, footprint: r.footprint || null });
      for (const s of r.surface || []) {
        const sp = compose(rp, s.position);
        const surf = { name: s.name, room: r.name, pose: sp, footprint: s.footprint, poi: [] };
        surfaces.push(surf);
        for (const p of s.poi || []) {
          const pp = compose(sp, p.position);
          const poi = { name: p.name, type: p.type, surface: s.name, pose: pp, footprint: p.footprint };
          pois.push(poi);
          surf.poi.push(poi);
        }
      }
    }
    return { rooms, surfaces, pois };
  }

  function bounds(flat) {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const add = (pts) => pts.forEach((p) => {
      x0 = Math.min(x0, p.x); y0 = Math.min(y0, p.y); x1 = Math.max(x1, p.x); y1 = Math.max(y1, p.y);
    });
    flat.rooms.forEach((r) => r.footprint && add(corners(r.pose, r.footprint)));
    flat.surfaces.forEach((s) => add(corners(s.pose, s.footprint)));
    flat.pois.forEach((p) => add(corners(p.pose, p.footprint)));
    if (!isFinite(x0)) return { x0: -1, y0: -1, x1: 1, y1: 1 };
    return { x0, y0, x1, y1 };
  }

  // ---- SVG ----------------------------------------------------------------------------
  /** Creates an SVG element with attributes; children appended. */
  function el(tag, attrs = {}, ...children) {
    const e = document.createElementNS(SVG_NS, tag);
    for (const [k, v] of Object.entries(attrs)) {
      if (v !== undefined && v !== null) e.setAttribute(k, String(v));
    }
    for (const c of children) {
      if (c === null || c === undefined) continue;
      e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c);
    }
    return e;
  }

  /** SVG user coordinates of the world are (x, -y): north up, metres. */
  const pts = (cs) => cs.map((p) => `${p.x.toFixed(4)},${(-p.y).toFixed(4)}`).join(' ');

  /** Draws rooms, surfaces (data-surface attribute) and POIs into group `g`.
   *  Returns the map surface name → polygon. */
  function drawLayout(g, flat, opts = {}) {
    const fs = opts.fontSize || 0.13;
    const polys = new Map();
    const rooms = el('g', { class: 'rooms' });
    for (const r of flat.rooms) {
      if (r.footprint) rooms.appendChild(el('polygon', { class: 'room', points: pts(corners(r.pose, r.footprint)) }));
    }
    g.appendChild(rooms);
    const roomLabels = el('g', { class: 'room-labels', 'aria-hidden': 'true' });
    for (const r of flat.rooms) {
      let lx = r.pose.x, ly = r.pose.y;
      if (r.footprint) {
        const cs = corners(r.pose, r.footprint);
        lx = Math.min(...cs.map((c) => c.x)) + 0.1;
        ly = Math.max(...cs.map((c) => c.y)) - 0.08;
        roomLabels.appendChild(el('text', { class: 'room-label', x: lx, y: -ly, 'font-size': fs * 1.3, 'dominant-baseline': 'hanging' }, r.name));
      } else {
        roomLabels.appendChild(el('text', { class: 'room-label', x: lx, y: -ly, 'font-size': fs * 1.3, 'text-anchor': 'middle' }, r.name));
      }
    }
    g.appendChild(roomLabels);
    const surfs = el('g', { class: 'surfaces' });
    for (const s of flat.surfaces) {
      const poly = el('polygon', { class: 'surface', points: pts(corners(s.pose, s.footprint)), 'data-surface': s.name });
      poly.appendChild(el('title', {}, `${s.name} (${s.room}), ${s.footprint.width.toFixed(2)} m × ${s.footprint.depth.toFixed(2)} m`));
      surfs.appendChild(poly);
      polys.set(s.name, poly);
    }
    g.appendChild(surfs);
    const pois = el('g', { class: 'pois' });
    for (const p of flat.pois) {
      const poly = el('polygon', { class: 'poi poi-' + String(p.type).toLowerCase().replace(/[^a-z0-9]+/g, '-'), points: pts(corners(p.pose, p.footprint)) });
      poly.appendChild(el('title', {}, `${p.name} (${p.type}) at ${p.surface}`));
      pois.appendChild(poly);
    }
    g.appendChild(pois);
    const labels = el('g', { class: 'labels', 'aria-hidden': 'true' });
    if (opts.poiLabels !== false) {
      for (const p of flat.pois) {
        labels.appendChild(el('text', { class: 'poi-label', x: p.pose.x, y: -p.pose.y, 'font-size': fs * 0.7, 'text-anchor': 'middle', 'dominant-baseline': 'central' }, p.name));
      }
    }
    for (const s of flat.surfaces) {
      labels.appendChild(el('text', { class: 'surface-label', x: s.pose.x, y: -s.pose.y, 'font-size': fs, 'text-anchor': 'middle', 'dominant-baseline': 'central' }, s.name));
    }
    g.appendChild(labels);
    return polys;
  }

  /** Draws one item at a world pose: its footprint (a rectangle), a heading tick along its x axis. */
  function drawItem(item, pose, fp, cls, label) {
    const f = fp || { width: 0.12, depth: 0.12 };
    const g = el('g', { class: 'item ' + (cls || ''), transform: `translate(${pose.x.toFixed(4)},${(-pose.y).toFixed(4)}) rotate(${(-pose.theta * 180 / Math.PI).toFixed(2)})` });
    const w = f.width, d = f.depth;
    g.appendChild(el('rect', { class: 'item-body', x: -w / 2, y: -d / 2, width: w, height: d, rx: Math.min(w, d) * 0.25 }));
    g.appendChild(el('line', { class: 'item-heading', x1: 0, y1: 0, x2: w / 2, y2: 0 }));
    if (label) g.appendChild(el('title', {}, label));
    return g;
  }

  /** Stable colour per name (palette readable on white, colour-blind friendly-ish). */
  const PALETTE = ['#0072b2', '#d55e00', '#009e73', '#cc79a7', '#e69f00', '#56b4e9', '#6a3d9a', '#8c564b', '#b8860b', '#1f4e79'];
  function colour(i) { return PALETTE[((i % PALETTE.length) + PALETTE.length) % PALETTE.length]; }

  function escapeHtml(s) {
    return String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));
  }

  function fmtTime(ms) {
    if (ms === null || ms === undefined) return '—';
    return new Date(ms).toISOString().replace('T', ' ').replace(/\.\d+Z$/, ' UTC');
  }

  /** A wide table inside a labelled region that scrolls sideways on a narrow screen and
   *  can be focused, so keyboard users can scroll it too (WCAG 2.1.1). */
  function scrollBox(tableHtml, label) {
    const d = document.createElement('div');
    d.className = 'table-scroll';
    d.tabIndex = 0;
    d.setAttribute('role', 'region');
    d.setAttribute('aria-label', label);
    d.innerHTML = tableHtml;
    return d;
  }

  return { api, apiOptional, authorize, scrollBox, apiAll, has, ApiError, wrap, compose, inverse, relative, corners, flatten, bounds, el, pts, drawLayout, drawItem, colour, escapeHtml, fmtTime, SVG_NS };
})();
