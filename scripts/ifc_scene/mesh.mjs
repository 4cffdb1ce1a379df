// Product geometry from web-ifc: placed geometries -> triangles in metres, z up.
// web-ifc gives y-up coordinates (IFC (x, y, z) -> (x, z, -y)); we undo that
// after applying each placed geometry's flatTransformation (column-major 4x4).

// One placed geometry: {alpha, v: [x,y,z,...] z-up, t: [i,j,k,...]}.
function placedPiece(api, modelID, pg) {
  const g = api.GetGeometry(modelID, pg.geometryExpressID);
  const raw = api.GetVertexArray(g.GetVertexData(), g.GetVertexDataSize());
  const idx = api.GetIndexArray(g.GetIndexData(), g.GetIndexDataSize());
  const m = pg.flatTransformation;
  const n = raw.length / 6;  // x y z nx ny nz per vertex
  const v = new Float64Array(3 * n);
  for (let k = 0; k < n; ++k) {
    const x = raw[6 * k], y = raw[6 * k + 1], z = raw[6 * k + 2];
    const X = m[0] * x + m[4] * y + m[8] * z + m[12];
    const Y = m[1] * x + m[5] * y + m[9] * z + m[13];
    const Z = m[2] * x + m[6] * y + m[10] * z + m[14];
    v[3 * k] = X;
    v[3 * k + 1] = -Z;
    v[3 * k + 2] = Y;
  }
  const t = Uint32Array.from(idx);
  g.delete();
  return { alpha: pg.color.w, v, t };
}

function meshPieces(api, modelID, mesh) {
  const pieces = [];
  const geoms = mesh.geometries;
  for (let i = 0; i < geoms.size(); ++i) pieces.push(placedPiece(api, modelID, geoms.get(i)));
  return pieces;
}

// Every product web-ifc streams (not IfcSpace / IfcOpeningElement): eid -> pieces.
export function streamAll(api, modelID) {
  const out = new Map();
  api.StreamAllMeshes(modelID, (mesh) => {
    const pieces = meshPieces(api, modelID, mesh);
    if (pieces.length) out.set(mesh.expressID, pieces);
  });
  return out;
}

// The given products (e.g. IfcSpace, IfcOpeningElement ids): eid -> pieces.
export function streamIds(api, modelID, ids) {
  const out = new Map();
  if (!ids.length) return out;
  api.StreamMeshes(modelID, ids, (mesh) => {
    const pieces = meshPieces(api, modelID, mesh);
    if (pieces.length) out.set(mesh.expressID, pieces);
  });
  return out;
}

// Unit normal and doubled area of triangle (a, b, c) of piece p.
export function triangleNormal(v, a, b, c) {
  const ux = v[3 * b] - v[3 * a], uy = v[3 * b + 1] - v[3 * a + 1], uz = v[3 * b + 2] - v[3 * a + 2];
  const wx = v[3 * c] - v[3 * a], wy = v[3 * c + 1] - v[3 * a + 1], wz = v[3 * c + 2] - v[3 * a + 2];
  const nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
  const len = Math.hypot(nx, ny, nz);
  return len > 0 ? { n: [nx / len, ny / len, nz / len], area2: len } : { n: [0, 0, 0], area2: 0 };
}

// Calls f(a, b, c, pieceIndex, piece) for every non-degenerate triangle (vertex indices per piece).
export function forTriangles(pieces, f) {
  pieces.forEach((p, pi) => {
    for (let k = 0; k + 2 < p.t.length; k += 3) {
      const a = p.t[k], b = p.t[k + 1], c = p.t[k + 2];
      const tn = triangleNormal(p.v, a, b, c);
      if (tn.area2 > 1e-10) f(a, b, c, tn, p, pi);
    }
  });
}

// Axis-aligned bounds of pieces: {min: [x,y,z], max: [x,y,z]} or null.
export function bounds(pieces) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (const p of pieces)
    for (let k = 0; k < p.v.length; k += 3)
      for (let d = 0; d < 3; ++d) {
        lo[d] = Math.min(lo[d], p.v[k + d]);
        hi[d] = Math.max(hi[d], p.v[k + d]);
      }
  return lo[0] <= hi[0] ? { min: lo, max: hi } : null;
}

// Distinct vertices of pieces rounded to 1 mm, as [[x,y,z], ...].
export function distinctVertices(pieces) {
  const seen = new Map();
  for (const p of pieces)
    for (let k = 0; k < p.v.length; k += 3) {
      const q = [p.v[k], p.v[k + 1], p.v[k + 2]].map((x) => Math.round(x * 1000) / 1000);
      seen.set(q.join(','), q);
    }
  return [...seen.values()];
}
