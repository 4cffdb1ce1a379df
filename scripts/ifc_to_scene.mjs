#!/usr/bin/env node
// IFC -> scan2bim mesh scene (samples/README.md, "Mesh scenes"): every visible
// product's triangles in metres with z up, tagged with product and class;
// IfcSpace as rooms; doors and windows with their openings and host walls.
//
//   node scripts/ifc_to_scene.mjs MODEL.ifc -o SCENE.json [--name NAME]
//        [--door-state open|closed|mixed]
//
// Doors: as --door-state says; without it, a door that scan2bim's own
// model.ifc gives a detected state (Scan2BIM_Detection.State) keeps it, every
// other door is open.
//
// Needs web-ifc 0.0.78 in tools/node (scripts/install-deps.sh).
import fs from 'fs';
import path from 'path';
import W, { WEB_IFC_VERSION, webIfcMessages } from './ifc_scene/web_ifc.mjs';
import { IfcModel } from './ifc_scene/model.mjs';
import { streamAll, streamIds, forTriangles, bounds, distinctVertices } from './ifc_scene/mesh.mjs';
import { productRole, roleClass, isGlass, triangleClass, isDoor, isWindow, CLASS_NAMES } from './ifc_scene/classify.mjs';
import { spaceRoom, outline } from './ifc_scene/rooms.mjs';
import { deriveRooms } from './ifc_scene/derive_rooms.mjs';

const MIN_ROOM_HEIGHT_M = 1.5;  // thinner IfcSpaces are not rooms (e.g. a beam modelled as a space)
const MIN_ROOM_AREA_M2 = 0.5;
const DETECTION_PSET = 'Scan2BIM_Detection';  // what formats/ifc_elements.cc writes per element
const r4 = (x) => Math.round(x * 1e4) / 1e4;

function parseArgs(argv) {
  const a = { input: null, output: null, name: null, doorState: 'open', doorStateGiven: false };
  for (let i = 0; i < argv.length; ++i) {
    const k = argv[i];
    if (k === '-o' || k === '--output') a.output = argv[++i];
    else if (k === '--name') a.name = argv[++i];
    else if (k === '--door-state') a.doorState = argv[++i], a.doorStateGiven = true;
    else if (k === '-h' || k === '--help') a.help = true;
    else if (k.startsWith('-')) throw new Error(`unknown option ${k}`);
    else a.input = k;
  }
  if (!['open', 'closed', 'mixed'].includes(a.doorState)) throw new Error('--door-state must be open, closed or mixed');
  return a;
}

class Exporter {
  constructor(api, modelID, warnings) {
    this.api = api;
    this.m = new IfcModel(api, modelID);
    this.warnings = warnings;
    this.storeys = this.m.storeys();
    this.storeyIndex = new Map(this.storeys.map((s, i) => [s.eid, i]));
    this.parent = this.m.aggregation();
    this.inside = this.m.containment();
    this.children = new Map();
    for (const [c, p] of this.parent) { if (!this.children.has(p)) this.children.set(p, []); this.children.get(p).push(c); }
    this.open = this.m.openings();
    this.storeyMemo = new Map();
  }

  // IfcDoor / IfcWindow and their IFC4 *StandardCase subtypes.
  doorIds() { return [W.IFCDOOR, W.IFCDOORSTANDARDCASE].filter(Boolean).flatMap((t) => this.m.ids(t)); }
  windowIds() { return [W.IFCWINDOW, W.IFCWINDOWSTANDARDCASE].filter(Boolean).flatMap((t) => this.m.ids(t)); }

  storeyOf(eid, depth = 0) {
    if (this.storeyIndex.has(eid)) return this.storeyIndex.get(eid);
    if (this.storeyMemo.has(eid)) return this.storeyMemo.get(eid);
    let s = -1;
    const up = this.inside.get(eid) ?? this.parent.get(eid);
    if (up !== undefined && depth < 50) s = this.storeyOf(up, depth + 1);
    this.storeyMemo.set(eid, s);
    return s;
  }

  // Storey by height for products the spatial structure does not place.
  storeyByZ(z) {
    let s = this.storeys.length ? 0 : -1;
    this.storeys.forEach((st, i) => { if (st.elevation <= z + 0.1) s = i; });
    return s;
  }

  ancestors(eid) {
    const out = [];
    for (let p = this.parent.get(eid); p !== undefined && out.length < 50; p = this.parent.get(p))
      out.push({ eid: p, ifc_class: this.m.typeName(p), predefined: this.m.attributes(p).predefined });
    return out;
  }

  // Products with geometry, plus every door and window; triangles of visible pieces.
  products(meshes) {
    const doorIds = this.doorIds(), windowIds = this.windowIds();
    const eids = [...new Set([...meshes.keys(), ...doorIds, ...windowIds])].sort((a, b) => a - b);
    const out = { list: [], index: new Map(), vertices: [], triangles: [], tri_product: [], tri_class: [],
                  glass_triangles: 0, glass: new Map() };
    for (const eid of eids) {
      const at = this.m.attributes(eid), ifcClass = this.m.typeName(eid);
      const role = productRole(ifcClass, at.predefined, this.ancestors(eid));
      const pieces = meshes.get(eid) || [];
      const b = bounds(pieces);
      let storey = this.storeyOf(eid);
      if (storey < 0 && b) storey = this.storeyByZ(b.min[2]);
      const p = { ifc_class: ifcClass, global_id: at.global_id, name: at.name, storey,
                  class: roleClass(role), role, parent: -1, eid };
      const index = out.list.length;
      out.list.push(p);
      out.index.set(eid, index);
      for (const piece of pieces) this.addPiece(out, index, role, ifcClass, piece);
    }
    for (const p of out.list) {
      const up = this.parent.get(p.eid);
      if (up !== undefined && out.index.has(up)) p.parent = out.index.get(up);
    }
    return out;
  }

  addPiece(out, index, role, ifcClass, piece) {
    if (isGlass(role, ifcClass, piece.alpha)) {
      out.glass_triangles += piece.t.length / 3;
      if (!out.glass.has(index)) out.glass.set(index, []);
      out.glass.get(index).push(piece);
      return;
    }
    const base = out.vertices.length / 3;
    for (const x of piece.v) out.vertices.push(r4(x));
    forTriangles([piece], (a, b, c, tn) => {
      out.triangles.push(base + a, base + b, base + c);
      out.tri_product.push(index);
      out.tri_class.push(triangleClass(role, tn.n));
    });
  }

  rooms(products, meshes) {
    const spaceIds = this.m.ids(W.IFCSPACE).sort((a, b) => a - b);
    const spaces = streamIds(this.api, this.m.id, spaceIds);
    const rooms = [], skipped = [];
    for (const eid of spaceIds) {
      const at = this.m.attributes(eid);
      const pieces = spaces.get(eid) || [];
      const r = pieces.length ? spaceRoom(pieces) : { problem: 'no geometry' };
      const height = r.top_z - r.floor_z;
      let problem = r.problem;
      if (!problem && height < MIN_ROOM_HEIGHT_M) problem = `only ${height.toFixed(2)} m tall`;
      if (!problem && r.area < MIN_ROOM_AREA_M2) problem = `only ${r.area.toFixed(2)} m2`;
      let storey = this.storeyOf(eid);
      if (storey < 0 && !r.problem) storey = this.storeyByZ(r.floor_z);
      const info = { name: at.name || at.long_name, long_name: at.long_name, global_id: at.global_id, storey };
      if (problem) { skipped.push({ ...info, reason: problem }); continue; }
      delete r.problem;
      rooms.push({ ...info, source: 'IfcSpace', ...r });
    }
    // A model without usable IfcSpace gets rooms from its walls, per storey.
    if (!rooms.length) for (let s = 0; s < this.storeys.length; ++s) rooms.push(...this.derivedRooms(s, products, meshes));
    const seen = new Map();
    for (const r of rooms) {  // unique names
      if (!r.name) r.name = `room_${rooms.indexOf(r)}`;
      const n = seen.get(r.name) || 0;
      seen.set(r.name, n + 1);
      if (n) r.name = `${r.name} #${n + 1}`;
    }
    return { rooms, skipped };
  }

  derivedRooms(s, products, meshes) {
    const blockers = [];
    let top = -Infinity;
    for (const [eid, pieces] of meshes) {
      const p = products.list[products.index.get(eid)];
      if (!p || p.storey !== s) continue;
      const blocks = ['wall', 'curtain_frame', 'glass', 'door', 'window'].includes(p.role) || p.ifc_class === 'IfcColumn';
      if (!blocks) continue;
      forTriangles(pieces, (a, b, c, tn, piece) => {
        const v = piece.v, P = (i) => [v[3 * i], v[3 * i + 1], v[3 * i + 2]];
        blockers.push([P(a), P(b), P(c)]);
        if (p.role === 'wall') top = Math.max(top, v[3 * a + 2], v[3 * b + 2], v[3 * c + 2]);
      });
    }
    const floor = this.storeys[s].elevation;
    if (!(top > floor + MIN_ROOM_HEIGHT_M)) top = floor + 3.0;
    const rooms = deriveRooms(blockers, floor, r4(top));
    if (!rooms.length && blockers.length) rooms.push(...this.slabRoom(s, products, meshes, r4(top)));
    rooms.forEach((r, k) => Object.assign(r, { name: `${this.storeys[s].name || 'storey ' + s} room ${k + 1}`,
                                               long_name: '', global_id: '', storey: s, source: r.source || 'wall section' }));
    if (rooms.length) this.warnings.push(`storey ${s} (${this.storeys[s].name}) has no IfcSpace: ${rooms.length} room(s) derived from ${rooms[0].source}`);
    return rooms;
  }

  // An open storey (walls or columns but no enclosed region): the top faces of
  // its floor slabs at the level holding most slab area near the storey elevation.
  slabRoom(s, products, meshes, top) {
    const elev = this.storeys[s].elevation, faces = [], bins = new Map();
    for (const [eid, pieces] of meshes) {
      const p = products.list[products.index.get(eid)];
      if (!p || (p.role !== 'slab' && p.role !== 'flooring')) continue;
      forTriangles(pieces, (a, b, c, tn, piece) => {
        const v = piece.v, z = (v[3 * a + 2] + v[3 * b + 2] + v[3 * c + 2]) / 3;
        if (tn.n[2] < 0.7 || Math.abs(z - elev) > 0.6) return;
        const area = 0.5 * tn.area2 * tn.n[2], bin = Math.round(z / 0.05);
        bins.set(bin, (bins.get(bin) || 0) + area);
        faces.push({ z, area, xy: [a, b, c].flatMap((i) => [r4(v[3 * i]), r4(v[3 * i + 1])]) });
      });
    }
    if (!faces.length) return [];
    const level = 0.05 * [...bins.entries()].sort((x, y) => y[1] - x[1] || x[0] - y[0])[0][0];
    const kept = faces.filter((f) => Math.abs(f.z - level) <= 0.1);
    const area = kept.reduce((n, f) => n + f.area, 0);
    if (!(area >= 2)) return [];
    const floor = kept.reduce((n, f) => n + f.area * f.z, 0) / area, footprint = kept.flatMap((f) => f.xy);
    return [{ floor_z: r4(floor), ceiling_z: top, top_z: top, area: r4(area), volume: r4(area * (top - floor)),
              polygon: outline(footprint), footprint, derived: true, source: 'floor slabs' }];
  }

  // Doors and windows: sizes, opening (IfcRelFillsElement, else by geometry) and host wall.
  // keepStates: a door whose scan2bim detection set says open or closed is
  // scanned so (a round trip scans the doors as they were found).
  openings(products, meshes, keepStates) {
    const detected = keepStates ? this.m.propertySet(DETECTION_PSET) : new Map();
    const openingIds = [...new Set([...this.open.host.keys(), ...this.open.fill.values()])].sort((a, b) => a - b);
    const openingMeshes = streamIds(this.api, this.m.id, openingIds);
    const filled = new Set(this.open.fill.values());
    const free = openingIds.filter((o) => !filled.has(o) && openingMeshes.has(o)).map((o) => ({ o, b: bounds(openingMeshes.get(o)) }));
    const items = [], users = new Map();  // users: opening -> number of doors / windows in it
    for (const [i, p] of products.list.entries()) {
      if (!isDoor(p.ifc_class) && !isWindow(p.ifc_class)) continue;
      const own = this.descendants(p.eid).flatMap((e) => meshes.get(e) || []);
      let opening = this.open.fill.get(p.eid), how = opening !== undefined ? 'IfcRelFillsElement' : null;
      if (opening === undefined) opening = this.matchOpening(own, free, (o) => { how = 'geometry'; return o; });
      if (opening !== undefined) users.set(opening, (users.get(opening) || 0) + 1);
      items.push({ i, p, own, opening, how });
    }
    const out = { doors: [], windows: [] };
    for (const { i, p, own, opening, how } of items) {
      const at = this.m.attributes(p.eid);
      const host = opening !== undefined ? this.open.host.get(opening) : undefined;
      // An opening shared by several elements (a row of windows) does not give
      // one element's size: the scene reader then measures the element itself.
      const single = opening !== undefined && users.get(opening) === 1 && openingMeshes.has(opening);
      const ov = single ? distinctVertices(openingMeshes.get(opening)) : null;
      const b = ov ? bounds([{ v: ov.flat() }]) : bounds(own);
      const e = { product: i, storey: p.storey, overall_width: at.overall_width, overall_height: at.overall_height,
                  host: host !== undefined && products.index.has(host) ? products.index.get(host) : -1,
                  host_from: host !== undefined ? how : null, opening: ov,
                  center: b ? b.min.map((x, d) => r4((x + b.max[d]) / 2)) : null,
                  bottom: b && p.storey >= 0 ? r4(b.min[2] - this.storeys[p.storey].elevation) : null };
      if (isWindow(p.ifc_class))
        e.glass_parts = this.descendants(p.eid).reduce((n, d) => n + (products.glass.get(products.index.get(d)) || []).length, 0);
      const state = detected.get(p.eid)?.State;
      if (isDoor(p.ifc_class) && (state === 'open' || state === 'closed')) e.state = state;
      (isDoor(p.ifc_class) ? out.doors : out.windows).push(e);
      if (e.host < 0) this.warnings.push(`${p.ifc_class} ${p.global_id} (${p.name}): no host wall found`);
    }
    return out;
  }

  // The element and everything aggregated below it.
  descendants(eid) {
    const out = [eid];
    for (let k = 0; k < out.length && out.length < 10000; ++k) out.push(...(this.children.get(out[k]) || []));
    return out;
  }

  // An unfilled opening whose box (grown 5 cm) holds the element's centre.
  matchOpening(pieces, free, found) {
    const b = bounds(pieces);
    if (!b) return undefined;
    const c = b.min.map((x, d) => (x + b.max[d]) / 2);
    for (const { o, b: ob } of free)
      if (ob && c.every((x, d) => x >= ob.min[d] - 0.05 && x <= ob.max[d] + 0.05)) return found(o);
    return undefined;
  }

  counts() {
    const n = (t) => this.m.ids(t).length;
    return { IfcBuildingStorey: n(W.IFCBUILDINGSTOREY), IfcSpace: n(W.IFCSPACE), IfcDoor: this.doorIds().length,
             IfcWindow: this.windowIds().length, IfcWall: n(W.IFCWALL), IfcWallStandardCase: n(W.IFCWALLSTANDARDCASE),
             IfcOpeningElement: n(W.IFCOPENINGELEMENT), IfcCovering: n(W.IFCCOVERING), IfcSlab: n(W.IFCSLAB) };
  }
}

function stats(products) {
  const tri = {};
  for (const c of products.tri_class) tri[CLASS_NAMES[c]] = (tri[CLASS_NAMES[c]] || 0) + 1;
  const roles = {};
  for (const p of products.list) roles[p.role] = (roles[p.role] || 0) + 1;
  return { triangles: products.tri_class.length, triangles_per_class: tri,
           glass_triangles_dropped: products.glass_triangles, products_per_role: roles };
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  if (args.help || !args.input || !args.output) {
    console.error('usage: node scripts/ifc_to_scene.mjs MODEL.ifc -o SCENE.json [--name NAME] [--door-state open|closed|mixed]');
    process.exit(args.help ? 0 : 2);
  }
  const api = new W.IfcAPI();
  await api.Init();
  const warnings = webIfcMessages;
  const scene = (() => {
    const modelID = api.OpenModel(new Uint8Array(fs.readFileSync(args.input)), { COORDINATE_TO_ORIGIN: false });
    if (modelID < 0) throw new Error(`web-ifc cannot open ${args.input}`);
    const ex = new Exporter(api, modelID, warnings);
    const meshes = streamAll(api, modelID);
    const products = ex.products(meshes);
    const { rooms, skipped } = ex.rooms(products, meshes);
    const { doors, windows } = ex.openings(products, meshes, !args.doorStateGiven);
    for (const s of skipped) warnings.push(`IfcSpace ${s.global_id} (${s.name}) is not a room: ${s.reason}`);
    return {
      format: 'scan2bim-mesh-scene', version: 1,
      name: args.name || path.basename(args.input).replace(/\.ifc$/i, ''),
      source: { file: path.basename(args.input), schema: api.GetModelSchema(modelID), exporter: 'scripts/ifc_to_scene.mjs',
                web_ifc: WEB_IFC_VERSION, length_unit_m: ex.m.scale },
      units: 'm', up: 'z', door_state: args.doorState, ifc_counts: ex.counts(), stats: stats(products),
      storeys: ex.storeys.map((s) => ({ name: s.name, global_id: s.global_id, elevation: r4(s.elevation) })),
      products: products.list.map(({ eid, ...p }) => p),
      rooms, skipped_spaces: skipped, doors, windows,
      vertices: products.vertices, triangles: products.triangles,
      triangle_product: products.tri_product, triangle_class: products.tri_class, warnings,
    };
  })();
  fs.writeFileSync(args.output, JSON.stringify(scene) + '\n');
  const s = scene.stats;
  console.error(`ifc_to_scene: ${args.input}: ${scene.products.length} products, ${s.triangles} triangles ` +
                `(${s.glass_triangles_dropped} glass dropped), ${scene.rooms.length} rooms, ${scene.doors.length} doors, ` +
                `${scene.windows.length} windows, ${scene.storeys.length} storeys, ${warnings.length} warnings -> ${args.output}`);
}

main().catch((e) => { console.error(`ifc_to_scene: ${e.message}`); process.exit(1); });
