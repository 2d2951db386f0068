// Unit checks of the pages' plain-JS helpers, run in Node without a browser: the pose
// algebra of static/common.js (thesis §4.2, docs/thesis-map.md) and the chart scales of static/charts.js.
import fs from 'node:fs';
import path from 'node:path';
import vm from 'node:vm';
import { repo, assert } from './lib.mjs';

function load() {
  const ctx = { document: { createElementNS: () => ({ setAttribute() {}, appendChild() {} }), createTextNode: () => ({}) }, fetch: () => { throw new Error('no fetch'); } };
  vm.createContext(ctx);
  for (const f of ['common.js', 'charts.js']) vm.runInContext(fs.readFileSync(path.join(repo, 'static', f), 'utf8') + `\n;globalThis.SPAT = typeof SPAT !== 'undefined' ? SPAT : undefined; globalThis.Charts = typeof Charts !== 'undefined' ? Charts : undefined;`, ctx, { filename: f });
  return ctx;
}

const close = (a, b, eps = 1e-9) => Math.abs(a - b) <= eps;
const poseClose = (a, b, eps = 1e-9) => close(a.x, b.x, eps) && close(a.y, b.y, eps) && close(Math.atan2(Math.sin(a.theta - b.theta), Math.cos(a.theta - b.theta)), 0, eps);

export default async function unit() {
  const { SPAT, Charts } = load();
  const { compose, inverse, relative, wrap, flatten, corners } = SPAT;
  // Standard homogeneous transform: T(1, 0, π/2) · (1, 0) = (1, 1).
  const a = { x: 1, y: 0, theta: Math.PI / 2 };
  assert(poseClose(compose(a, { x: 1, y: 0, theta: 0 }), { x: 1, y: 1, theta: Math.PI / 2 }), 'compose rotates then translates');
  let seed = 42;
  const rnd = () => ((seed = (seed * 16807) % 2147483647) / 2147483647) * 8 - 4;
  for (let i = 0; i < 500; i++) {
    const p = { x: rnd(), y: rnd(), theta: rnd() }, q = { x: rnd(), y: rnd(), theta: rnd() };
    assert(poseClose(compose(p, inverse(p)), { x: 0, y: 0, theta: 0 }, 1e-9), 'p ∘ p⁻¹ = identity');
    assert(poseClose(compose(p, relative(p, q)), q, 1e-9), 'p ∘ (p⁻¹ ∘ q) = q');
    const w = wrap(p.theta * 3);
    assert(w > -Math.PI && w <= Math.PI, 'wrap lands in (−π, π]');
  }
  assert(close(wrap(-Math.PI), Math.PI), 'wrap(−π) = π');
  // World poses of a layout: surface = room ∘ surface, POI = surface ∘ POI.
  const layout = { rooms: [{ name: 'R', position: { x: 2, y: 1, theta: Math.PI / 2 }, surface: [{ name: 'T', position: { x: 1, y: 0, theta: 0 }, footprint: { width: 1, depth: 0.5 }, poi: [{ name: 'C', type: 'Chair', position: { x: 0, y: 0.5, theta: 0 }, footprint: { width: 0.4, depth: 0.4 } }] }] }] };
  const flat = flatten(layout);
  assert(poseClose(flat.surfaces[0].pose, { x: 2, y: 2, theta: Math.PI / 2 }), 'surface in the world frame');
  assert(poseClose(flat.pois[0].pose, { x: 1.5, y: 2, theta: Math.PI / 2 }), 'POI in the world frame');
  const cs = corners(flat.surfaces[0].pose, flat.surfaces[0].footprint);
  assert(close(Math.max(...cs.map((c) => c.y)) - Math.min(...cs.map((c) => c.y)), 1) && close(Math.max(...cs.map((c) => c.x)) - Math.min(...cs.map((c) => c.x)), 0.5), 'a turned footprint swaps its extents');
  // Scales: nice ticks cover the domain; integer ticks for counts.
  const s = Charts.linear(0, 3, 0, 100, 5, true, true);
  assert(Array.from(s.ticks()).every((t) => Number.isInteger(t)), 'count axes tick on integers');
  const l = Charts.linear(0.13, 0.87, 0, 100);
  assert(l.domain[0] <= 0.13 && l.domain[1] >= 0.87, 'nice domain covers the data');
  // 2-σ ellipse of a diagonal covariance reaches 2σ along each axis.
  const id = (v) => v;
  const d = Charts.ellipsePath([0, 0], [[0.04, 0], [0, 0.01]], id, id);
  const xs = [...d.matchAll(/[ML](-?[\d.]+),(-?[\d.]+)/g)].map((m) => [Number(m[1]), Number(m[2])]);
  assert(close(Math.max(...xs.map((p) => p[0])), 0.4, 0.06) && close(Math.max(...xs.map((p) => p[1])), 0.2, 0.06), '2-σ ellipse extents');
}
