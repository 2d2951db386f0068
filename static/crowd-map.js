// The crowd page's map view (thesis §5.3.1, Fig. 5.1): the viewBox maths of zooming and
// panning, a label layout in which no two labels overlap and none is cut off, and the help
// text that matches the input in use (pointer, touch or keyboard).

/** Screen geometry of an SVG with preserveAspectRatio "xMidYMid meet" showing viewBox v:
 *  the scale (px per user unit) and the screen position of the user point (0, 0). */
function meet(svg, v) {
  const r = svg.getBoundingClientRect();
  const s = Math.min(r.width / v.w, r.height / v.h) || 1;
  return { r, s, ox: r.left + (r.width - v.w * s) / 2 - v.x * s, oy: r.top + (r.height - v.h * s) / 2 - v.y * s };
}

/** The view of width `w` (height keeps the aspect of `from`) that shows the world point
 *  `world` at screen point `screen`. World y is up, SVG user y is down. */
export function viewAt(svg, from, w, world, screen) {
  const h = from.h * (w / from.w);
  const probe = { x: 0, y: 0, w, h };
  const m = meet(svg, probe);
  // screen = ox + (u − x)·s with ox for x = 0; solve for x (and y alike).
  return { x: world.x - (screen.x - m.ox) / m.s, y: -world.y - (screen.y - m.oy) / m.s, w, h };
}

/** Centre of the SVG element on the screen. */
export function screenCentre(svg) {
  const r = svg.getBoundingClientRect();
  return { x: r.left + r.width / 2, y: r.top + r.height / 2 };
}

/** Zooming for the page's state `st` ({view, home}); `svg()` gives the map element. */
export function makeZoom(svg, st, applyView) {
  /** Zoom limits: from half a metre across to four homes. */
  const clampWidth = (w) => Math.max(0.5, Math.min(w, st.home.w * 4));
  const centre = () => ({ x: st.view.x + st.view.w / 2, y: -(st.view.y + st.view.h / 2) });
  /** Scales the view by k about world point `about`, which stays where it is on the screen
   *  (the wheel; the buttons and keys about the centre). */
  function zoomAbout(from, k, about) {
    const w = clampWidth(from.w * k);
    const kk = w / from.w;
    const ax = about.x, ay = -about.y;
    st.view = { x: ax - (ax - from.x) * kk, y: ay - (ay - from.y) * kk, w, h: from.h * kk };
    applyView();
  }
  /** Scales the view by k and brings world point `about` to the centre of the map (a tap
   *  or a double click on it). */
  function zoomCentre(k, about) {
    st.view = viewAt(svg(), st.view, clampWidth(st.view.w * k), about, screenCentre(svg()));
    applyView();
  }
  return { centre, clampWidth, zoomAbout, zoomCentre };
}

// ---- labels ---------------------------------------------------------------------------
const PAD = 2; // px kept free around a label

const overlaps = (a, b) => a.left < b.right - 0.5 && b.left < a.right - 0.5 && a.top < b.bottom - 0.5 && b.top < a.bottom - 0.5;
const inside = (a, box) => a.left >= box.left && a.right <= box.right && a.top >= box.top && a.bottom <= box.bottom;
const shift = (a, dx, dy) => ({ left: a.left + dx, right: a.right + dx, top: a.top + dy, bottom: a.bottom + dy });

/** Candidate offsets (px) for a label of rect L around the shape of rect S it names. */
function candidates(kind, L, S) {
  const w = L.right - L.left, h = L.bottom - L.top;
  const cx = (S.left + S.right) / 2, cy = (S.top + S.bottom) / 2;
  const lx = (L.left + L.right) / 2, ly = (L.top + L.bottom) / 2;
  if (kind === 'room') {
    // Inside the room along its walls, then just above it.
    const p = 3;
    const left = S.left + p - L.left, right = S.right - p - L.right, top = S.top + p - L.top, bottom = S.bottom - p - L.bottom;
    return [[left, top], [right, top], [left, bottom], [right, bottom], [cx - lx, top], [cx - lx, bottom], [left, S.top - PAD - L.bottom], [left, S.bottom + PAD - L.top]];
  }
  // A surface, POI or item: on it, then above, below, left and right of it.
  const above = S.top - PAD - h / 2 - ly, below = S.bottom + PAD + h / 2 - ly;
  const leftOf = S.left - PAD - w / 2 - lx, rightOf = S.right + PAD + w / 2 - lx;
  return [[cx - lx, cy - ly], [cx - lx, above], [cx - lx, below], [leftOf, cy - ly], [rightOf, cy - ly], [leftOf, above], [rightOf, above], [leftOf, below], [rightOf, below]];
}

/**
 * Lays out the map's labels greedily by priority: each takes the first candidate position
 * that stays inside the visible map, off the `obstacles` (screen rects of overlaid tools),
 * and clear of every label placed before it; a label with no such position is hidden until
 * a zoom makes room. `entries`: [{text, shape, kind, priority}] with `shape` the element it
 * names. Returns the number of labels hidden.
 */
export function layoutLabels(svg, entries, obstacles = []) {
  const ctm = svg.getScreenCTM();
  if (!ctm) return 0;
  const s = Math.hypot(ctm.a, ctm.b) || 1; // px per user unit
  const box = svg.getBoundingClientRect();
  const visible = entries.filter((e) => e.text.isConnected && getComputedStyle(e.text).display !== 'none');
  // Back to the anchor position, then measure everything in one layout pass.
  for (const e of visible) {
    const t = e.text;
    if (!t.dataset.x) { t.dataset.x = t.getAttribute('x'); t.dataset.y = t.getAttribute('y'); }
    t.setAttribute('x', t.dataset.x);
    t.setAttribute('y', t.dataset.y);
    t.classList.remove('label-hidden');
  }
  const rects = visible.map((e) => ({ e, L: e.text.getBoundingClientRect(), S: e.shape ? e.shape.getBoundingClientRect() : null }));
  rects.sort((a, b) => a.e.priority - b.e.priority);
  const taken = obstacles.filter(Boolean).map((o) => shift(o, 0, 0));
  let hidden = 0;
  for (const { e, L, S } of rects) {
    const cand = S ? candidates(e.kind, L, S) : [[0, 0]];
    let placed = null;
    for (const [dx, dy] of cand) {
      const R = shift(L, dx, dy);
      const padded = { left: R.left - PAD, right: R.right + PAD, top: R.top - PAD, bottom: R.bottom + PAD };
      if (!inside(R, box)) continue;
      if (taken.some((t) => overlaps(padded, t))) continue;
      placed = { R, dx, dy };
      break;
    }
    if (!placed) {
      e.text.classList.add('label-hidden');
      hidden += 1;
      continue;
    }
    taken.push(placed.R);
    if (placed.dx || placed.dy) {
      e.text.setAttribute('x', String(Number(e.text.dataset.x) + placed.dx / s));
      e.text.setAttribute('y', String(Number(e.text.dataset.y) + placed.dy / s));
    }
  }
  return hidden;
}

/** Each label drawn by SPAT.drawLayout into `stat`, with the shape it names. */
export function labelsOf(stat, flat, polys) {
  const roomPolys = [...stat.querySelectorAll('polygon.room')];
  const withFootprint = flat.rooms.filter((r) => r.footprint);
  const poiPolys = stat.querySelectorAll('polygon.poi');
  const area = (f) => f.width * f.depth;
  return [
    ...[...stat.querySelectorAll('text.room-label')].map((t, i) => ({ text: t, shape: flat.rooms[i].footprint ? roomPolys[withFootprint.indexOf(flat.rooms[i])] : null, kind: 'room', priority: 5 })),
    // Bigger surfaces first: the small ones have more room around them to move to.
    ...[...stat.querySelectorAll('text.surface-label')].map((t, i) => ({ text: t, shape: polys.get(flat.surfaces[i].name), kind: 'surface', name: flat.surfaces[i].name, base: 3 + 1 / (1 + area(flat.surfaces[i].footprint)) })),
    ...[...stat.querySelectorAll('text.poi-label')].map((t, i) => ({ text: t, shape: poiPolys[i], kind: 'poi', priority: 6 })),
  ];
}

/** Lays out the crowd map's labels: the pending item's name first, then the surface it is
 *  on (or the one under the pointer), placed items, the other surfaces, rooms, POIs. The
 *  `overlays` (map tools, the confirm panel) are kept clear while shown. */
export function layoutMap(svg, st, dyn, overlays) {
  const entries = st.labels.slice();
  for (const t of dyn.querySelectorAll('text.item-label')) entries.push({ text: t, shape: t.previousSibling, kind: 'item', priority: t.dataset.pending ? 0 : 2 });
  for (const e of entries) {
    if (e.kind === 'surface') e.priority = st.pending && st.pending.surface === e.name ? 1 : st.hover === e.name ? 1.5 : e.base;
  }
  return layoutLabels(svg, entries, overlays.filter((o) => o && !o.hidden).map((o) => o.getBoundingClientRect()));
}

// ---- which input is in use -----------------------------------------------------------
/** Tracks the input in use ('pointer' | 'touch' | 'keyboard') on <body data-input> and
 *  calls `changed(mode)` when it changes; the help text shows the matching steps. */
export function trackInput(changed) {
  const coarse = window.matchMedia && window.matchMedia('(pointer: coarse)').matches;
  let mode = null;
  const set = (m) => {
    if (m === mode) return;
    mode = m;
    document.body.dataset.input = m;
    for (const el of document.querySelectorAll('[data-for-input]')) el.hidden = !el.dataset.forInput.split(' ').includes(m);
    changed(m);
  };
  set(coarse ? 'touch' : 'pointer');
  window.addEventListener('pointerdown', (e) => set(e.pointerType === 'touch' ? 'touch' : 'pointer'), true);
  window.addEventListener('pointermove', (e) => { if (e.pointerType === 'mouse' && (e.movementX || e.movementY)) set('pointer'); }, true);
  window.addEventListener('keydown', (e) => {
    if (['Tab', 'Enter', ' ', 'ArrowLeft', 'ArrowRight', 'ArrowUp', 'ArrowDown'].includes(e.key)) set('keyboard');
  }, true);
  return () => mode;
}

// ---- dragging an item from the tray ------------------------------------------------------
/** A chip showing the dragged item's name that follows the finger (above it, so the finger
 *  does not hide it). */
export function dragChip(name, colour) {
  const d = document.createElement('div');
  d.className = 'drag-chip';
  d.setAttribute('aria-hidden', 'true');
  d.style.setProperty('--c', colour);
  d.textContent = name;
  document.body.appendChild(d);
  return {
    move(x, y) { d.style.transform = `translate(${Math.round(x)}px, ${Math.round(y - 44)}px) translate(-50%, -100%)`; },
    remove() { d.remove(); },
  };
}

// ---- gestures on the map and from the tray -----------------------------------------------
const HOLD_MS = 350; // press and hold before the finger carries the item instead of the map
const SLOP = 6; // px a press may wander and still count as a tap

/**
 * Binds mouse, touch and pen input (thesis §5.3.1): the surface under the pointer turns
 * green (`allowed`) while an item is chosen, under a mouse by hovering and under a finger
 * while it touches; a tap or click puts the item there. An item is also dragged from the
 * tray onto a surface, or carried after a press and hold on the map. One finger or the
 * mouse pans, two fingers pinch to zoom about their midpoint and twist to turn the item
 * being placed; a tap (no item chosen), a double click or the wheel zooms.
 * `m` gives the page's state and actions: {svg, st, hit, toWorld, placeAt, render,
 * setStatus, ghost, setHover, applyView, zoomAbout, zoomCentre, surfacePose, compose,
 * relative, wrap, clampPending, colourOf, tray}.
 */
export function bindMap(m) {
  const { svg, st } = m;
  const pointers = new Map();
  let mode = null; // 'click' | 'pan' | 'rotate' | 'move' | 'pinch' | 'carry'
  let start = null;
  let pinch = null;
  let hold = null;
  let lastType = 'mouse';
  const chosen = () => !!(st.selected || st.pending);
  const surfaceAt = (e) => (overMap(e) ? m.hit(m.toWorld(e)) : null);
  const overMap = (e) => {
    const r = svg.getBoundingClientRect();
    return e.clientX >= r.left && e.clientX <= r.right && e.clientY >= r.top && e.clientY <= r.bottom;
  };
  /** Green surface and a faint preview of the item where it would go. */
  const preview = (e, h, showGhost) => {
    m.setHover(h ? h.surface.name : null);
    const item = st.pending ? st.pending.item : st.selected;
    m.ghost(h && item && showGhost ? { item, pose: m.compose(h.surface.pose, { x: h.local.x, y: h.local.y, theta: st.pending ? st.pending.pose.theta : 0 }) } : null);
  };
  const drop = (h, what) => {
    m.setHover(null);
    m.ghost(null);
    if (h) m.placeAt(h.surface.name, h.local);
    else m.setStatus(`That is not a surface: ${what} goes on a surface (the light boxes).`, 'warn');
  };

  svg.addEventListener('pointerdown', (e) => {
    lastType = e.pointerType;
    svg.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    clearTimeout(hold);
    if (pointers.size >= 2) {
      const [a, b] = [...pointers.values()];
      pinch = {
        d: Math.hypot(a.x - b.x, a.y - b.y), angle: Math.atan2(b.y - a.y, b.x - a.x), view: Object.assign({}, st.view),
        mid: m.toWorld({ clientX: (a.x + b.x) / 2, clientY: (a.y + b.y) / 2 }), theta: st.pending ? st.pending.pose.theta : null,
      };
      mode = 'pinch';
      preview(e, null, false);
      return;
    }
    start = { x: e.clientX, y: e.clientY, view: Object.assign({}, st.view), scale: svg.getScreenCTM().a };
    if (e.target.id === 'rot-handle') mode = 'rotate';
    else if (st.pending && e.target.closest && e.target.closest('.item.pending')) mode = 'move';
    else mode = 'click';
    if (mode !== 'click') e.preventDefault();
    if (mode === 'click' && e.pointerType !== 'mouse' && chosen()) {
      // No hover on a touch screen: the surface under the finger turns green at once, and
      // after a press and hold the finger carries the item instead of panning the map.
      preview(e, surfaceAt(e), false);
      const at = { clientX: e.clientX, clientY: e.clientY };
      hold = setTimeout(() => {
        if (mode !== 'click') return;
        mode = 'carry';
        preview(at, surfaceAt(at), true);
        m.setStatus('Move your finger to a surface (it turns green) and lift it to put the item there.');
      }, HOLD_MS);
    }
  });

  svg.addEventListener('pointermove', (e) => {
    if (pointers.has(e.pointerId)) pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    const w = m.toWorld(e);
    if (mode === 'pinch' && pointers.size >= 2) {
      const [a, b] = [...pointers.values()];
      const d = Math.hypot(a.x - b.x, a.y - b.y);
      if (pinch.d > 0 && d > 0) {
        // The world point first under the fingers' midpoint stays under their midpoint.
        const width = m.clampWidth(pinch.view.w * (pinch.d / d));
        st.view = viewAt(svg, pinch.view, width, pinch.mid, { x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 });
        m.applyView();
      }
      if (st.pending && pinch.theta !== null) {
        // Screen angles grow clockwise, world angles anticlockwise.
        st.pending.pose.theta = m.wrap(pinch.theta - (Math.atan2(b.y - a.y, b.x - a.x) - pinch.angle));
        m.render();
      }
      return;
    }
    if (mode === 'rotate' && st.pending) {
      const wp = m.compose(m.surfacePose(st.pending.surface), st.pending.pose);
      st.pending.pose.theta = m.wrap(Math.atan2(w.y - wp.y, w.x - wp.x) - m.surfacePose(st.pending.surface).theta);
      m.render();
      return;
    }
    if (mode === 'move' && st.pending) {
      const local = m.relative(m.surfacePose(st.pending.surface), { x: w.x, y: w.y, theta: 0 });
      st.pending.pose.x = local.x;
      st.pending.pose.y = local.y;
      m.clampPending();
      m.render();
      return;
    }
    if (mode === 'carry') {
      e.preventDefault();
      preview(e, surfaceAt(e), true);
      return;
    }
    if (mode === 'click' && start && Math.hypot(e.clientX - start.x, e.clientY - start.y) > SLOP) {
      mode = 'pan';
      clearTimeout(hold);
      if (e.pointerType !== 'mouse') preview(e, null, false);
    }
    if (mode === 'pan') {
      const k = 1 / start.scale;
      st.view = Object.assign({}, start.view, { x: start.view.x - (e.clientX - start.x) * k, y: start.view.y - (e.clientY - start.y) * k });
      m.applyView();
      return;
    }
    if (e.pointerType === 'mouse' || mode === 'click') preview(e, chosen() ? m.hit(w) : null, e.pointerType === 'mouse' && !st.pending);
  });

  const end = (e) => {
    const was = pointers.size === 1 ? mode : null;
    pointers.delete(e.pointerId);
    clearTimeout(hold);
    if (pointers.size === 0) {
      if (e.type === 'pointerup' && (was === 'click' || was === 'carry')) {
        const w = m.toWorld(e);
        const h = m.hit(w);
        if (chosen()) {
          if (e.pointerType !== 'mouse') m.setHover(null);
          if (h || st.selected) drop(h, st.selected || st.pending.item);
        } else if (was === 'click' && e.pointerType === 'touch') {
          m.zoomCentre(0.5, w); // a tap with nothing chosen zooms in, the tapped point to the centre
        }
      } else if (e.pointerType !== 'mouse') {
        preview(e, null, false);
      }
      mode = null;
      start = null;
      pinch = null;
    } else if (pointers.size === 1) {
      mode = null;
    }
  };
  svg.addEventListener('pointerup', end);
  svg.addEventListener('pointercancel', end);
  svg.addEventListener('pointerleave', (e) => {
    if (!mode && e.pointerType === 'mouse') preview(e, null, false);
  });
  // A press and hold carries the item: no context menu (or text selection) on the map.
  svg.addEventListener('contextmenu', (e) => e.preventDefault());
  svg.addEventListener('dblclick', (e) => {
    // A double tap already zoomed twice through the taps.
    if (!chosen() && lastType === 'mouse') m.zoomCentre(0.5, m.toWorld(e));
  });
  svg.addEventListener('wheel', (e) => {
    e.preventDefault();
    m.zoomAbout(st.view, Math.exp(e.deltaY * 0.0015), m.toWorld(e));
  }, { passive: false });

  // Drag an item from the tray onto the map (mouse, pen or finger).
  let drag = null;
  let suppressClick = false; // the click that ends a drag (if the browser sends one)
  // A new press starts a new gesture: its click is a real one.
  document.addEventListener('pointerdown', () => { suppressClick = false; }, true);
  m.tray.addEventListener('pointerdown', (e) => {
    const b = e.target.closest('.item-btn');
    if (!b || b.disabled || e.button > 0) return;
    drag = { id: e.pointerId, item: b.dataset.item, x: e.clientX, y: e.clientY, chip: null };
  });
  document.addEventListener('pointermove', (e) => {
    if (!drag || e.pointerId !== drag.id) return;
    if (!drag.chip) {
      if (Math.hypot(e.clientX - drag.x, e.clientY - drag.y) <= SLOP) return;
      st.pending = null;
      st.selected = drag.item;
      m.render();
      drag.chip = dragChip(drag.item, m.colourOf(drag.item));
      m.setStatus(`Drop ${drag.item} on a surface: it turns green where it can go.`);
    }
    e.preventDefault();
    drag.chip.move(e.clientX, e.clientY);
    preview(e, surfaceAt(e), true);
  });
  const dragEnd = (e) => {
    if (!drag || e.pointerId !== drag.id) return;
    const d = drag;
    drag = null;
    if (!d.chip) return;
    d.chip.remove();
    suppressClick = true;
    if (e.type === 'pointerup' && overMap(e)) drop(surfaceAt(e), d.item);
    else {
      preview(e, null, false);
      m.setStatus(`${d.item} chosen: drop it on a surface, or tap one.`);
    }
  };
  document.addEventListener('pointerup', dragEnd);
  document.addEventListener('pointercancel', dragEnd);
  // The click that ends a drag on the item's own button must not toggle the choice off.
  m.tray.addEventListener('click', (e) => {
    if (suppressClick) { suppressClick = false; e.stopPropagation(); e.preventDefault(); }
  }, true);
}

// ---- keys ---------------------------------------------------------------------------------
/** Keys: on the focused map the arrows pan and + / − zoom; with an item put on a surface
 *  the arrows move it (Shift: ×5), Q / E turn it, Enter confirms and Escape cancels. */
export function bindKeys(m) {
  const { st } = m;
  document.addEventListener('keydown', (e) => {
    if (!st.pending) {
      if (e.key === 'Escape' && st.selected) { st.selected = null; m.render(); }
      if (e.target === m.svg) {
        // The focused map pans with the arrow keys and zooms with + and −.
        const v = st.view, dx = v.w * 0.1, dy = v.h * 0.1;
        const pan = { ArrowLeft: [-dx, 0], ArrowRight: [dx, 0], ArrowUp: [0, -dy], ArrowDown: [0, dy] }[e.key];
        if (pan) {
          st.view = Object.assign({}, v, { x: v.x + pan[0], y: v.y + pan[1] });
          m.applyView();
          e.preventDefault();
        } else if (e.key === '+' || e.key === '=') {
          m.zoomAbout(st.view, 0.5, m.centre());
          e.preventDefault();
        } else if (e.key === '-') {
          m.zoomAbout(st.view, 2, m.centre());
          e.preventDefault();
        }
      }
      return;
    }
    const tag = e.target && e.target.tagName;
    if (tag === 'SELECT' || tag === 'INPUT' || tag === 'TEXTAREA') return;
    const big = e.shiftKey ? 5 : 1;
    const handled = {
      q: () => m.rotate(m.step), Q: () => m.rotate(m.step), '[': () => m.rotate(m.step),
      e: () => m.rotate(-m.step), E: () => m.rotate(-m.step), ']': () => m.rotate(-m.step),
      ArrowLeft: () => m.nudge(-m.nudgeStep * big, 0), ArrowRight: () => m.nudge(m.nudgeStep * big, 0),
      ArrowUp: () => m.nudge(0, m.nudgeStep * big), ArrowDown: () => m.nudge(0, -m.nudgeStep * big),
      Escape: m.cancel,
      Enter: () => { if (tag !== 'BUTTON') m.confirm(); else return false; },
    }[e.key];
    if (handled && handled() !== false) e.preventDefault();
  });
}
