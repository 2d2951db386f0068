// Small SVG charts for the dashboards: bars, scatter with 2-σ ellipses, lines, timelines.
// Every chart has axes with units, a legend when it has several series, role="img" with a
// label, and its marks carry class "mark" (the e2e tests count them).
'use strict';

const Charts = (() => {
  const { el } = SPAT;

  function niceStep(span, n) {
    const raw = span / Math.max(1, n);
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    const m = raw / p;
    return (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * p;
  }

  /** Linear scale from [d0, d1] to [r0, r1] with nice ticks. */
  function linear(d0, d1, r0, r1, nTicks = 5, nice = true, integer = false) {
    if (!(d1 > d0)) { d0 -= 0.5; d1 += 0.5; }
    let step = niceStep(d1 - d0, nTicks);
    if (integer) step = Math.max(1, Math.round(step));
    if (nice) { d0 = Math.floor(d0 / step) * step; d1 = Math.ceil(d1 / step) * step; }
    const f = (v) => r0 + ((v - d0) / (d1 - d0)) * (r1 - r0);
    f.domain = [d0, d1];
    f.ticks = () => {
      const out = [];
      for (let v = Math.ceil(d0 / step) * step; v <= d1 + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
      return out;
    };
    f.step = step;
    return f;
  }

  function fmt(v, step) {
    const d = step >= 1 ? 0 : Math.min(4, Math.ceil(-Math.log10(step)));
    return v.toFixed(d);
  }

  function frame(opts) {
    const W = opts.width || 560, H = opts.height || 320;
    const m = Object.assign({ top: 14, right: 16, bottom: 46, left: 58 }, opts.margin || {});
    const svg = el('svg', { class: 'chart', style: `max-width:${W}px`, viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': opts.label || opts.title || 'chart', 'data-chart': opts.id || '' });
    if (opts.title) svg.appendChild(el('title', {}, opts.title));
    return { svg, W, H, m, x0: m.left, x1: W - m.right, y0: H - m.bottom, y1: m.top };
  }

  function axes(f, x, y, opts) {
    const g = el('g', { class: 'axes' });
    const grid = el('g', { class: 'grid' });
    const ax = el('g', { class: 'axis axis-x' });
    const ay = el('g', { class: 'axis axis-y' });
    ax.appendChild(el('line', { x1: f.x0, x2: f.x1, y1: f.y0, y2: f.y0 }));
    ay.appendChild(el('line', { x1: f.x0, x2: f.x0, y1: f.y0, y2: f.y1 }));
    if (x && x.ticks) {
      for (const t of x.ticks()) {
        const px = x(t);
        ax.appendChild(el('line', { x1: px, x2: px, y1: f.y0, y2: f.y0 + 4 }));
        ax.appendChild(el('text', { x: px, y: f.y0 + 15, 'text-anchor': 'middle' }, (opts.xFormat || ((v) => fmt(v, x.step)))(t)));
        if (opts.gridX) grid.appendChild(el('line', { x1: px, x2: px, y1: f.y0, y2: f.y1 }));
      }
    }
    if (y && y.ticks) {
      for (const t of y.ticks()) {
        const py = y(t);
        ay.appendChild(el('line', { x1: f.x0 - 4, x2: f.x0, y1: py, y2: py }));
        ay.appendChild(el('text', { x: f.x0 - 7, y: py + 4, 'text-anchor': 'end' }, (opts.yFormat || ((v) => fmt(v, y.step)))(t)));
        grid.appendChild(el('line', { x1: f.x0, x2: f.x1, y1: py, y2: py }));
      }
    }
    g.appendChild(grid);
    g.appendChild(ax);
    g.appendChild(ay);
    if (opts.xLabel) g.appendChild(el('text', { class: 'axis-title', x: (f.x0 + f.x1) / 2, y: f.H - 8, 'text-anchor': 'middle' }, opts.xLabel));
    if (opts.yLabel) g.appendChild(el('text', { class: 'axis-title', x: 14, y: (f.y0 + f.y1) / 2, 'text-anchor': 'middle', transform: `rotate(-90 14 ${(f.y0 + f.y1) / 2})` }, opts.yLabel));
    f.svg.appendChild(g);
  }

  function legend(f, entries, opts = {}) {
    if (!entries.length) return;
    const g = el('g', { class: 'legend', transform: `translate(${opts.x !== undefined ? opts.x : f.x1 - 150},${f.y1 + 4})` });
    g.appendChild(el('rect', { x: -4, y: -4, width: opts.width || 150, height: entries.length * 16 + 6, fill: '#fff', 'fill-opacity': 0.85, stroke: '#ccc' }));
    entries.forEach((e, i) => {
      const yy = i * 16;
      if (e.shape === 'line') g.appendChild(el('line', { x1: 0, x2: 14, y1: yy + 6, y2: yy + 6, stroke: e.colour, 'stroke-width': 3, 'stroke-dasharray': e.dash || null }));
      else g.appendChild(el('rect', { x: 0, y: yy, width: 12, height: 12, fill: e.colour }));
      g.appendChild(el('text', { x: 18, y: yy + 10 }, e.label));
    });
    f.svg.appendChild(g);
  }

  /** Vertical bars. data: [{label, value, colour?, title?}] */
  function bars(data, opts = {}) {
    const f = frame(Object.assign({ margin: { bottom: opts.rotateLabels ? 86 : 50 } }, opts));
    const max = Math.max(1, ...data.map((d) => d.value));
    const y = linear(0, opts.yMax !== undefined ? opts.yMax : max, f.y0, f.y1, 5, true, opts.integer !== false);
    const bw = (f.x1 - f.x0) / Math.max(1, data.length);
    axes(f, null, y, opts);
    const g = el('g', { class: 'marks' });
    const barW = Math.min(bw * 0.7, 90);
    data.forEach((d, i) => {
      const x = f.x0 + i * bw + (bw - barW) / 2;
      const top = y(d.value);
      const r = el('rect', { class: 'bar mark', x, y: top, width: barW, height: Math.max(0, f.y0 - top), fill: d.colour || SPAT.colour(0) }, el('title', {}, d.title || `${d.label}: ${d.value}`));
      g.appendChild(r);
      g.appendChild(el('text', { x: x + barW / 2, y: top - 4, 'text-anchor': 'middle' }, opts.valueFormat ? opts.valueFormat(d.value) : String(d.value)));
      const lx = x + barW / 2, ly = f.y0 + 14;
      g.appendChild(el('text', opts.rotateLabels ? { x: lx, y: ly, 'text-anchor': 'end', transform: `rotate(-35 ${lx} ${ly})` } : { x: lx, y: ly, 'text-anchor': 'middle' }, d.label));
    });
    f.svg.appendChild(g);
    if (opts.legend) legend(f, opts.legend);
    return f.svg;
  }

  /** Horizontal bars (for rankings). data: [{label, value, colour?, title?}], value in [0, xMax]. */
  function hbars(data, opts = {}) {
    const rowH = 24;
    const f = frame(Object.assign({}, opts, { height: Math.max(120, data.length * rowH + 70), margin: { left: opts.left || 130, bottom: 46, top: 12, right: 56 } }));
    const x = linear(0, opts.xMax !== undefined ? opts.xMax : Math.max(opts.integer ? 1 : 1e-9, ...data.map((d) => d.value)), f.x0, f.x1, 5, opts.xMax === undefined, !!opts.integer);
    axes(f, x, null, Object.assign({ gridX: true }, opts));
    const g = el('g', { class: 'marks' });
    data.forEach((d, i) => {
      const yy = f.y1 + i * rowH + 4;
      g.appendChild(el('text', { x: f.x0 - 6, y: yy + 13, 'text-anchor': 'end' }, d.label));
      g.appendChild(el('rect', { class: 'bar mark', x: f.x0, y: yy, width: Math.max(0, x(d.value) - f.x0), height: rowH - 8, fill: d.colour || SPAT.colour(0) }, el('title', {}, d.title || `${d.label}: ${d.value}`)));
      g.appendChild(el('text', { x: Math.max(f.x0, x(d.value)) + 4, y: yy + 13 }, opts.valueFormat ? opts.valueFormat(d.value) : String(d.value)));
    });
    f.svg.appendChild(g);
    return f.svg;
  }

  /** 2-σ ellipse of a 2×2 covariance [[a, b], [b, c]] as an SVG path in pixel space. */
  function ellipsePath(mean, cov, x, y, k = 2) {
    const a = cov[0][0], b = cov[0][1], c = cov[1][1];
    const tr = (a + c) / 2, det = Math.sqrt(Math.max(0, ((a - c) / 2) ** 2 + b * b));
    const l1 = Math.max(0, tr + det), l2 = Math.max(0, tr - det);
    const ang = Math.abs(b) < 1e-15 ? (a >= c ? 0 : Math.PI / 2) : Math.atan2(l1 - a, b);
    const pts = [];
    for (let i = 0; i <= 48; i++) {
      const t = (i / 48) * 2 * Math.PI;
      const ex = k * Math.sqrt(l1) * Math.cos(t), ey = k * Math.sqrt(l2) * Math.sin(t);
      const px = mean[0] + ex * Math.cos(ang) - ey * Math.sin(ang);
      const py = mean[1] + ex * Math.sin(ang) + ey * Math.cos(ang);
      pts.push(`${i ? 'L' : 'M'}${x(px).toFixed(1)},${y(py).toFixed(1)}`);
    }
    return pts.join('') + 'Z';
  }

  /** Scatter plot with equal metric axes. series: [{label, colour, points: [{x, y, title?}]}],
   *  ellipses: [{mean: [x, y], cov: [[..],[..]], colour, chosen}], means: [{x, y, label}]. */
  function scatter(series, opts = {}) {
    const lw = opts.legend && opts.legend.length ? 130 : 0; // legend column right of the plot
    const f = frame(Object.assign({ width: 420 + lw, height: 360 }, opts, opts.width ? { width: opts.width + lw } : {}, { margin: Object.assign({ right: 16 + lw }, opts.margin || {}) }));
    const all = series.flatMap((s) => s.points);
    for (const e of opts.ellipses || []) {
      const sx = 2 * Math.sqrt(Math.max(0, e.cov[0][0])), sy = 2 * Math.sqrt(Math.max(0, e.cov[1][1]));
      all.push({ x: e.mean[0] - sx, y: e.mean[1] - sy }, { x: e.mean[0] + sx, y: e.mean[1] + sy });
    }
    if (opts.extent) all.push({ x: opts.extent.x0, y: opts.extent.y0 }, { x: opts.extent.x1, y: opts.extent.y1 });
    for (const sh of opts.shapes || []) {
      const r = Math.hypot(sh.footprint.width, sh.footprint.depth) / 2;
      all.push({ x: sh.pose.x - r, y: sh.pose.y - r }, { x: sh.pose.x + r, y: sh.pose.y + r });
    }
    let xa = Math.min(...all.map((p) => p.x)), xb = Math.max(...all.map((p) => p.x));
    let ya = Math.min(...all.map((p) => p.y)), yb = Math.max(...all.map((p) => p.y));
    if (!all.length) { xa = -1; xb = 1; ya = -1; yb = 1; }
    // Equal scale on both axes: widen the smaller span.
    const pw = f.x1 - f.x0, ph = f.y0 - f.y1;
    const span = Math.max((xb - xa) / pw, (yb - ya) / ph, 1e-6) * 1.08;
    const cx = (xa + xb) / 2, cy = (ya + yb) / 2;
    const x = linear(cx - (span * pw) / 2, cx + (span * pw) / 2, f.x0, f.x1, 5, false);
    const y = linear(cy - (span * ph) / 2, cy + (span * ph) / 2, f.y0, f.y1, 5, false);
    axes(f, x, y, Object.assign({ gridX: true }, opts));
    const clip = 'clip' + Math.random().toString(36).slice(2, 8);
    f.svg.appendChild(el('defs', {}, el('clipPath', { id: clip }, el('rect', { x: f.x0, y: f.y1, width: pw, height: ph }))));
    const g = el('g', { class: 'marks', 'clip-path': `url(#${clip})` });
    if (opts.extent) {
      const e = opts.extent;
      g.appendChild(el('rect', { class: 'extent', x: x(e.x0), y: y(e.y1), width: x(e.x1) - x(e.x0), height: y(e.y0) - y(e.y1), fill: '#f3ecdc', stroke: '#8a7650' }));
    }
    for (const s of series) {
      for (const p of s.points) {
        const c = el('circle', { class: 'point mark', cx: x(p.x), cy: y(p.y), r: opts.r || 3.2, fill: p.colour || s.colour, 'fill-opacity': 0.75, stroke: '#222', 'stroke-width': 0.4 });
        if (p.title) c.appendChild(el('title', {}, p.title));
        g.appendChild(c);
      }
    }
    const unit = x(1) - x(0); // pixels per metre (equal on both axes)
    for (const sh of opts.shapes || []) {
      const w = sh.footprint.width * unit, d = sh.footprint.depth * unit;
      const gg = el('g', { class: 'shape mark', transform: `translate(${x(sh.pose.x).toFixed(1)},${y(sh.pose.y).toFixed(1)}) rotate(${(-(sh.pose.theta || 0) * 180 / Math.PI).toFixed(1)})` });
      gg.appendChild(el('rect', { x: -w / 2, y: -d / 2, width: w, height: d, rx: Math.min(w, d) * 0.2, fill: sh.colour, 'fill-opacity': sh.reference ? 0.35 : 0.8, stroke: '#222', 'stroke-width': 1 }));
      if (!sh.reference) gg.appendChild(el('line', { x1: 0, y1: 0, x2: w / 2, y2: 0, stroke: '#fff', 'stroke-width': 2 }));
      if (sh.title) gg.appendChild(el('title', {}, sh.title));
      g.appendChild(gg);
      if (sh.label) g.appendChild(el('text', { x: x(sh.pose.x), y: y(sh.pose.y) - Math.max(w, d) / 2 - 4, 'text-anchor': 'middle', class: 'shape-label' }, sh.label));
    }
    for (const e of opts.ellipses || []) {
      g.appendChild(el('path', { class: 'ellipse' + (e.chosen ? ' chosen' : ''), d: ellipsePath(e.mean, e.cov, x, y), stroke: e.colour || '#333', 'stroke-dasharray': e.chosen ? null : '5 3' }, el('title', {}, e.title || '2σ ellipse')));
    }
    for (const mpt of opts.means || []) {
      const px = x(mpt.x), py = y(mpt.y);
      g.appendChild(el('path', { class: 'mean', d: `M${px - 7},${py}L${px + 7},${py}M${px},${py - 7}L${px},${py + 7}`, stroke: '#000', 'stroke-width': 2.5 }, el('title', {}, mpt.label || 'chosen mean')));
    }
    f.svg.appendChild(g);
    if (opts.legend) legend(f, opts.legend, { x: f.x1 + 12, width: lw - 16 });
    return f.svg;
  }

  /** Line chart. series: [{label, colour, dash?, points: [{x, y}]}]. */
  function lines(series, opts = {}) {
    const f = frame(Object.assign({}, opts, { margin: Object.assign({ right: opts.legend !== false ? 175 : 16 }, opts.margin || {}) }));
    const all = series.flatMap((s) => s.points);
    const x = linear(opts.xMin !== undefined ? opts.xMin : Math.min(...all.map((p) => p.x)), opts.xMax !== undefined ? opts.xMax : Math.max(...all.map((p) => p.x)), f.x0, f.x1, 6, opts.niceX !== false);
    const y = linear(opts.yMin !== undefined ? opts.yMin : Math.min(0, ...all.map((p) => p.y)), opts.yMax !== undefined ? opts.yMax : Math.max(...all.map((p) => p.y)), f.y0, f.y1, 5, false);
    axes(f, x, y, Object.assign({ gridX: true }, opts));
    const g = el('g', { class: 'marks' });
    for (const s of series) {
      const d = s.points.map((p, i) => `${i ? 'L' : 'M'}${x(p.x).toFixed(1)},${y(p.y).toFixed(1)}`).join('');
      g.appendChild(el('path', { class: 'line mark', d, fill: 'none', stroke: s.colour, 'stroke-width': 2.2, 'stroke-dasharray': s.dash || null }, el('title', {}, s.label)));
    }
    f.svg.appendChild(g);
    if (opts.legend !== false) legend(f, series.map((s) => ({ label: s.label, colour: s.colour, shape: 'line', dash: s.dash })), { x: f.x1 + 16 });
    return f.svg;
  }

  /** Timeline: one row per category, a dot per event. events: [{t, row, colour?, title}] */
  function timeline(rows, events, opts = {}) {
    const rowH = 22;
    const f = frame(Object.assign({}, opts, { height: Math.max(rows.length * rowH, (opts.legend || []).length * 16 + 8) + 70, margin: { left: opts.left || 120, bottom: 48, top: 12, right: opts.legend ? 175 : 20 } }));
    const ts = events.map((e) => e.t);
    const x = linear(Math.min(...ts), Math.max(...ts), f.x0, f.x1, 6, false);
    axes(f, x, null, Object.assign({ gridX: true }, opts));
    const g = el('g', { class: 'marks' });
    rows.forEach((r, i) => {
      const yy = f.y1 + i * rowH + rowH / 2;
      g.appendChild(el('text', { x: f.x0 - 6, y: yy + 4, 'text-anchor': 'end' }, r));
      g.appendChild(el('line', { x1: f.x0, x2: f.x1, y1: yy, y2: yy, stroke: '#e3e6ea' }));
    });
    for (const e of events) {
      const i = rows.indexOf(e.row);
      const yy = f.y1 + i * rowH + rowH / 2;
      g.appendChild(el('circle', { class: 'event mark', cx: x(e.t), cy: yy, r: 4, fill: e.colour || SPAT.colour(0), stroke: e.stroke || 'none', 'stroke-width': 2 }, el('title', {}, e.title || '')));
    }
    f.svg.appendChild(g);
    if (opts.legend) legend(f, opts.legend, { x: f.x1 + 16 });
    return f.svg;
  }

  // Presentation properties copied from the page's stylesheet into a downloaded figure, so
  // the file looks as it does on the page without style.css.
  const STYLE_PROPS = ['fill', 'fill-opacity', 'stroke', 'stroke-width', 'stroke-dasharray', 'stroke-opacity', 'opacity',
    'font-family', 'font-size', 'font-weight', 'font-style', 'text-anchor', 'dominant-baseline', 'visibility'];

  /** A standalone SVG document of `svg` as drawn now: computed styles inlined, the
   *  namespace and a white background set, the caption kept as <desc>. */
  function standalone(svg, caption) {
    const copy = svg.cloneNode(true);
    const from = [svg, ...svg.querySelectorAll('*')];
    const to = [copy, ...copy.querySelectorAll('*')];
    from.forEach((node, i) => {
      const cs = getComputedStyle(node);
      const decl = STYLE_PROPS.map((p) => `${p}:${cs.getPropertyValue(p)}`).filter((d) => !d.endsWith(':')).join(';');
      if (decl) to[i].setAttribute('style', decl);
    });
    copy.setAttribute('xmlns', SPAT.SVG_NS);
    const vb = (svg.getAttribute('viewBox') || '').split(/\s+/).map(Number);
    if (vb.length === 4 && vb.every(Number.isFinite)) {
      copy.setAttribute('width', String(vb[2]));
      copy.setAttribute('height', String(vb[3]));
      const bg = document.createElementNS(SPAT.SVG_NS, 'rect');
      bg.setAttribute('x', vb[0]); bg.setAttribute('y', vb[1]); bg.setAttribute('width', vb[2]); bg.setAttribute('height', vb[3]);
      bg.setAttribute('fill', '#ffffff');
      copy.insertBefore(bg, copy.firstChild);
    }
    if (caption) {
      const d = document.createElementNS(SPAT.SVG_NS, 'desc');
      d.textContent = caption;
      copy.insertBefore(d, copy.firstChild);
    }
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + new XMLSerializer().serializeToString(copy);
  }

  /** A button that saves `svg` as `<name>.svg` (the chart's data-chart id by default). */
  function downloadButton(svg, caption) {
    const name = (svg.getAttribute('data-chart') || svg.id || 'figure').replace(/[^A-Za-z0-9_-]+/g, '-') || 'figure';
    const b = document.createElement('button');
    b.type = 'button';
    b.className = 'download-svg';
    b.textContent = 'Download SVG';
    b.setAttribute('aria-label', `Download SVG: ${svg.getAttribute('aria-label') || name}`);
    b.dataset.file = name + '.svg';
    b.addEventListener('click', () => {
      const url = URL.createObjectURL(new Blob([standalone(svg, caption)], { type: 'image/svg+xml' }));
      const a = document.createElement('a');
      a.href = url;
      a.download = name + '.svg';
      document.body.appendChild(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
    });
    return b;
  }

  /** Wraps a chart in a <figure> with a caption and a "Download SVG" button. */
  function figure(svg, caption) {
    const fig = document.createElement('figure');
    fig.className = 'chart';
    fig.appendChild(svg);
    if (caption) {
      const c = document.createElement('figcaption');
      c.textContent = caption;
      c.appendChild(document.createTextNode(' '));
      c.appendChild(downloadButton(svg, caption));
      fig.appendChild(c);
    } else {
      fig.appendChild(downloadButton(svg, ''));
    }
    return fig;
  }

  return { linear, bars, hbars, scatter, lines, timeline, figure, standalone, downloadButton, ellipsePath, legend };
})();
