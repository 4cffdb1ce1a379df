// Rooms for storeys without IfcSpace: the cross-section of walls, doors,
// windows (glass included), curtain walls and columns at CUT_M above the
// storey floor is rasterised; cells not reached by a flood fill from outside
// form enclosed regions, each region of at least MIN_AREA_M2 one room.
import { loopsFromEdges } from './rooms.mjs';

const CELL_M = 0.05;       // raster resolution
const CUT_M = 1.2;         // section height above the storey floor (above sills, below heads)
const MIN_AREA_M2 = 2.0;   // smaller enclosed regions are cupboards / solids, not rooms
const MIN_INRADIUS_M = 0.5;  // and so are slivers (e.g. between the leaves of a double wall)
const MARGIN_M = 0.5;      // free border around the section so the fill starts outside

// Segment where triangle (a, b, c) crosses the plane z = h, or null.
function cut(a, b, c, h) {
  const pts = [];
  for (const [p, q] of [[a, b], [b, c], [c, a]]) {
    const dp = p[2] - h, dq = q[2] - h;
    if ((dp < 0) === (dq < 0) || dp === dq) continue;
    const t = dp / (dp - dq);
    pts.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
  }
  return pts.length >= 2 ? pts : null;
}

class Grid {
  constructor(lo, hi) {
    this.x0 = lo[0] - MARGIN_M;
    this.y0 = lo[1] - MARGIN_M;
    this.nx = Math.ceil((hi[0] - lo[0] + 2 * MARGIN_M) / CELL_M) + 1;
    this.ny = Math.ceil((hi[1] - lo[1] + 2 * MARGIN_M) / CELL_M) + 1;
    this.cells = new Int32Array(this.nx * this.ny);  // 0 free, -1 blocked, -2 outside, >0 region
  }
  mark(x, y) {
    const i = Math.floor((x - this.x0) / CELL_M), j = Math.floor((y - this.y0) / CELL_M);
    if (i >= 0 && j >= 0 && i < this.nx && j < this.ny) this.cells[j * this.nx + i] = -1;
  }
  segment(p, q) {
    const n = Math.ceil(Math.hypot(q[0] - p[0], q[1] - p[1]) / (0.5 * CELL_M)) + 1;
    for (let k = 0; k <= n; ++k) this.mark(p[0] + (q[0] - p[0]) * k / n, p[1] + (q[1] - p[1]) * k / n);
  }
  // Flood fills free cells from `seed` with `value` (4-connected); returns the cell list.
  fill(seed, value) {
    const stack = [seed], out = [];
    this.cells[seed] = value;
    while (stack.length) {
      const c = stack.pop();
      out.push(c);
      const i = c % this.nx, j = (c - i) / this.nx;
      for (const [di, dj] of [[1, 0], [-1, 0], [0, 1], [0, -1]]) {
        const a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= this.nx || b >= this.ny) continue;
        const n = b * this.nx + a;
        if (this.cells[n] === 0) { this.cells[n] = value; stack.push(n); }
      }
    }
    return out;
  }
}

// Largest distance (metres, 4-connected steps) from a region cell to the region's border.
function inradius(grid, cells, value) {
  const dist = new Map(), queue = [];
  for (const c of cells) {
    const i = c % grid.nx, j = (c - i) / grid.nx;
    const edge = [[1, 0], [-1, 0], [0, 1], [0, -1]].some(([di, dj]) => {
      const a = i + di, b = j + dj;
      return a < 0 || b < 0 || a >= grid.nx || b >= grid.ny || grid.cells[b * grid.nx + a] !== value;
    });
    if (edge) { dist.set(c, 1); queue.push(c); }
  }
  let best = 0;
  for (let k = 0; k < queue.length; ++k) {
    const c = queue[k], d = dist.get(c);
    best = Math.max(best, d);
    for (const n of [c + 1, c - 1, c + grid.nx, c - grid.nx])
      if (grid.cells[n] === value && !dist.has(n)) { dist.set(n, d + 1); queue.push(n); }
  }
  return best * CELL_M;
}

// Footprint triangles (row runs as rectangles) and outline of a region's cells.
function regionGeometry(grid, cells, value) {
  const tris = [], edges = [], points = new Map();
  const X = (i) => Math.round((grid.x0 + i * CELL_M) * 1e4) / 1e4;
  const Y = (j) => Math.round((grid.y0 + j * CELL_M) * 1e4) / 1e4;
  const key = (i, j) => { const k = `${i},${j}`; points.set(k, [X(i), Y(j)]); return k; };
  for (const c of cells) {
    const i = c % grid.nx, j = (c - i) / grid.nx;
    const v = [key(i, j), key(i + 1, j), key(i + 1, j + 1), key(i, j + 1)];
    for (let e = 0; e < 4; ++e) edges.push([v[e], v[(e + 1) % 4]]);
    const left = i > 0 && grid.cells[c - 1] === value;
    if (left) continue;  // not the start of a run
    let e = i;
    while (e + 1 < grid.nx && grid.cells[j * grid.nx + e + 1] === value) ++e;
    const x0 = X(i), x1 = X(e + 1), y0 = Y(j), y1 = Y(j + 1);
    tris.push(x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1);
  }
  const loops = loopsFromEdges(edges, points);
  return { footprint: tris, polygon: loops.length ? loops[0] : [] };
}

// Rooms of one storey: blockers = [[a, b, c], ...] triangles (z up, metres).
export function deriveRooms(blockers, floorZ, topZ) {
  const h = floorZ + CUT_M;
  const segs = [];
  for (const [a, b, c] of blockers) {
    const s = cut(a, b, c, h);
    if (s) segs.push(s);
  }
  if (!segs.length) return [];
  const lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
  for (const s of segs) for (const p of s) for (let d = 0; d < 2; ++d) { lo[d] = Math.min(lo[d], p[d]); hi[d] = Math.max(hi[d], p[d]); }
  const grid = new Grid(lo, hi);
  for (const s of segs) grid.segment(s[0], s[1]);
  grid.fill(0, -2);  // cell 0 lies in the free margin: everything reachable is outside
  const rooms = [];
  let value = 0;
  for (let c = 0; c < grid.cells.length; ++c) {
    if (grid.cells[c] !== 0) continue;
    const cells = grid.fill(c, ++value);
    const area = cells.length * CELL_M * CELL_M;
    if (area < MIN_AREA_M2 || inradius(grid, cells, value) < MIN_INRADIUS_M) continue;
    const g = regionGeometry(grid, cells, value);
    rooms.push({ floor_z: floorZ, ceiling_z: topZ, top_z: topZ, area: Math.round(area * 1e4) / 1e4,
                 volume: Math.round(area * (topZ - floorZ) * 1e4) / 1e4, ...g, derived: true });
  }
  return rooms;
}
