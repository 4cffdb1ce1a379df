// IfcSpace geometry -> room: footprint (its down-facing triangles, 2D), outline
// polygon, floor / ceiling / top heights, area and volume.
import { forTriangles } from './mesh.mjs';

const DOWN_MAX_NZ = -0.9;  // footprint faces: (near) horizontal, facing down
const UP_MIN_NZ = 0.1;     // top faces, sloped ones included
const r4 = (x) => Math.round(x * 1e4) / 1e4;

function signedArea(poly) {
  let a = 0;
  for (let i = 0; i < poly.length; ++i) {
    const p = poly[i], q = poly[(i + 1) % poly.length];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a / 2;
}

// Drops vertices on a straight line between their neighbours.
function simplify(poly) {
  const out = [];
  for (let i = 0; i < poly.length; ++i) {
    const p = poly[(i + poly.length - 1) % poly.length], q = poly[i], r = poly[(i + 1) % poly.length];
    const cross = (q[0] - p[0]) * (r[1] - q[1]) - (q[1] - p[1]) * (r[0] - q[0]);
    if (Math.abs(cross) > 1e-7) out.push(q);
  }
  return out.length >= 3 ? out : poly;
}

// Closed loops from directed edges [[keyA, keyB], ...] after cancelling pairs
// a->b / b->a; points maps key -> [x, y]. Loops sorted by |area|, largest first.
export function loopsFromEdges(edges, points) {
  const count = new Map();
  for (const [a, b] of edges) count.set(`${a}|${b}`, (count.get(`${a}|${b}`) || 0) + 1);
  const next = new Map();
  for (const [k, n] of count) {  // keep the net count of a->b over b->a
    const [a, b] = k.split('|');
    const net = n - (count.get(`${b}|${a}`) || 0);
    for (let i = 0; i < net; ++i) {
      if (!next.has(a)) next.set(a, []);
      next.get(a).push(b);
    }
  }
  const loops = [];
  for (const start of [...next.keys()]) {
    while ((next.get(start) || []).length) {
      const loop = [start];
      let cur = next.get(start).pop();
      while (cur !== start && loop.length < 1e6) {
        loop.push(cur);
        const outs = next.get(cur);
        if (!outs || !outs.length) break;
        cur = outs.pop();
      }
      if (cur === start && loop.length >= 3) loops.push(simplify(loop.map((k) => points.get(k))));
    }
  }
  loops.sort((p, q) => Math.abs(signedArea(q)) - Math.abs(signedArea(p)));
  return loops;
}

// Outline of 2D triangles [x0,y0,x1,y1,x2,y2, ...]: the largest loop, counter-clockwise.
export function outline(tris2d) {
  const key = (x, y) => `${Math.round(x * 1000)},${Math.round(y * 1000)}`;
  const points = new Map(), edges = [];
  for (let k = 0; k + 5 < tris2d.length; k += 6) {
    const ks = [0, 1, 2].map((i) => {
      const x = tris2d[k + 2 * i], y = tris2d[k + 2 * i + 1], id = key(x, y);
      points.set(id, [r4(x), r4(y)]);
      return id;
    });
    const ccw = (tris2d[k + 2] - tris2d[k]) * (tris2d[k + 5] - tris2d[k + 1]) -
                (tris2d[k + 3] - tris2d[k + 1]) * (tris2d[k + 4] - tris2d[k]) > 0;
    const o = ccw ? ks : [ks[0], ks[2], ks[1]];
    for (let i = 0; i < 3; ++i) if (o[i] !== o[(i + 1) % 3]) edges.push([o[i], o[(i + 1) % 3]]);
  }
  const loops = loopsFromEdges(edges, points);
  if (!loops.length) return [];
  const poly = loops[0];
  return signedArea(poly) < 0 ? poly.reverse() : poly;
}

// Room data of an IfcSpace from its pieces, or {problem} when it is not a room.
export function spaceRoom(pieces) {
  const footprint = [];
  let area = 0, floorSum = 0, topArea = 0, topSum = 0, top = -Infinity, bottom = Infinity, vol6 = 0;
  forTriangles(pieces, (a, b, c, tn, p) => {
    const v = p.v;
    for (const i of [a, b, c]) { top = Math.max(top, v[3 * i + 2]); bottom = Math.min(bottom, v[3 * i + 2]); }
    vol6 += v[3 * a] * (v[3 * b + 1] * v[3 * c + 2] - v[3 * b + 2] * v[3 * c + 1]) -
            v[3 * a + 1] * (v[3 * b] * v[3 * c + 2] - v[3 * b + 2] * v[3 * c]) +
            v[3 * a + 2] * (v[3 * b] * v[3 * c + 1] - v[3 * b + 1] * v[3 * c]);
    const zc = (v[3 * a + 2] + v[3 * b + 2] + v[3 * c + 2]) / 3;
    const projected = 0.5 * tn.area2 * Math.abs(tn.n[2]);
    if (tn.n[2] < DOWN_MAX_NZ) {
      for (const i of [a, b, c]) footprint.push(r4(v[3 * i]), r4(v[3 * i + 1]));
      area += projected;
      floorSum += projected * zc;
    } else if (tn.n[2] > UP_MIN_NZ) {
      topArea += projected;
      topSum += projected * zc;
    }
  });
  if (!(area > 0)) return { problem: 'no down-facing faces (no footprint)' };
  const floor_z = floorSum / area;
  const ceiling_z = topArea > 0 ? topSum / topArea : top;
  const room = { floor_z: r4(floor_z), ceiling_z: r4(ceiling_z), top_z: r4(top), area: r4(area),
                 volume: r4(Math.abs(vol6) / 6), polygon: outline(footprint), footprint };
  if (bottom < floor_z - 0.05) room.note = 'geometry extends below its footprint';
  return room;
}
