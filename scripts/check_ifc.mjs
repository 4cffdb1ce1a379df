#!/usr/bin/env node
// Independent check of a model.ifc written by scan2bim, with web-ifc (pinned
// in tools/node, see scripts/install-deps.sh; WEB_IFC_DIR overrides):
// entity counts, the spatial tree, containment, voids / fills, geometry per
// product (triangles and enclosed volume), door / window sizes against their
// base quantities, wall layer sets and joins, styles, quantity and evidence
// sets per product, and the space boundaries (faces per space and class). Prints JSON; exit 1 when a check fails, 3 when
// web-ifc is missing.
// Usage: node scripts/check_ifc.mjs model.ifc
import fs from 'fs';
import W, { WEB_IFC_VERSION } from './ifc_scene/web_ifc.mjs';
import { streamAll, streamIds } from './ifc_scene/mesh.mjs';

const ref = (x) => (x && typeof x === 'object' && 'value' in x ? x.value : x);
const refs = (a) => (Array.isArray(a) ? a.map(ref) : []);
const PRODUCTS = ['IFCWALL', 'IFCDOOR', 'IFCWINDOW', 'IFCSLAB', 'IFCCOVERING', 'IFCSPACE'];
const COUNTED = ['IFCPROJECT', 'IFCSITE', 'IFCBUILDING', 'IFCBUILDINGSTOREY', ...PRODUCTS,
  'IFCOPENINGELEMENT', 'IFCRELVOIDSELEMENT', 'IFCRELFILLSELEMENT', 'IFCRELAGGREGATES',
  'IFCRELCONTAINEDINSPATIALSTRUCTURE', 'IFCRELCONNECTSPATHELEMENTS', 'IFCMATERIALLAYERSETUSAGE',
  'IFCELEMENTQUANTITY', 'IFCPROPERTYSET', 'IFCSTYLEDITEM', 'IFCRELSPACEBOUNDARY', 'IFCWALLSTANDARDCASE',
  'IFCPRESENTATIONSTYLEASSIGNMENT'];
const BOUNDING = ['IFCWALL', 'IFCDOOR', 'IFCWINDOW', 'IFCSLAB', 'IFCCOVERING'];
const QTO = { IFCWALL: 'Qto_WallBaseQuantities', IFCDOOR: 'Qto_DoorBaseQuantities', IFCWINDOW: 'Qto_WindowBaseQuantities',
  IFCSLAB: 'Qto_SlabBaseQuantities', IFCCOVERING: 'Qto_CoveringBaseQuantities', IFCSPACE: 'Qto_SpaceBaseQuantities' };
const EVIDENCE_PSET = 'Scan2BIM_Detection';

// Area of a closed 2D polyline (shoelace; the repeated last point adds nothing).
function polylineArea(pts) {
  let a2 = 0;
  for (let k = 0; k < pts.length; ++k) {
    const [x0, y0] = pts[k], [x1, y1] = pts[(k + 1) % pts.length];
    a2 += x0 * y1 - x1 * y0;
  }
  return Math.abs(a2) / 2;
}

// Enclosed volume of triangle pieces (divergence theorem; closed meshes only).
function volume(pieces) {
  let v6 = 0;
  for (const p of pieces)
    for (let k = 0; k + 2 < p.t.length; k += 3) {
      const [a, b, c] = [p.t[k], p.t[k + 1], p.t[k + 2]].map((i) => 3 * i);
      const ax = p.v[a], ay = p.v[a + 1], az = p.v[a + 2];
      const bx = p.v[b], by = p.v[b + 1], bz = p.v[b + 2];
      const cx = p.v[c], cy = p.v[c + 1], cz = p.v[c + 2];
      v6 += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    }
  return Math.abs(v6) / 6;
}
const triangles = (pieces) => pieces.reduce((n, p) => n + p.t.length / 3, 0);

function main(file) {
  const api = new W.IfcAPI();
  return api.Init().then(() => {
    const id = api.OpenModel(new Uint8Array(fs.readFileSync(file)), { COORDINATE_TO_ORIGIN: false });
    if (id < 0) throw new Error(`web-ifc cannot open ${file}`);
    const ids = (t) => { const v = api.GetLineIDsWithType(id, W[t]); const o = []; for (let i = 0; i < v.size(); ++i) o.push(v.get(i)); return o; };
    const line = (e) => api.GetLine(id, e);
    const type = (e) => api.GetNameFromTypeCode(api.GetLineType(id, e)).toUpperCase();
    const errors = [];
    const counts = {};
    for (const t of COUNTED) counts[t] = ids(t).length;
    for (const t of ['IFCWALLSTANDARDCASE', 'IFCPRESENTATIONSTYLEASSIGNMENT'])
      if (counts[t]) errors.push(`${t} used`);

    // Spatial tree by IfcRelAggregates.
    const parent = new Map();
    for (const r of ids('IFCRELAGGREGATES').map(line))
      for (const c of refs(r.RelatedObjects)) parent.set(c, ref(r.RelatingObject));
    const expectParent = (child, want) => {
      for (const c of ids(child)) {
        const p = parent.get(c);
        if (p === undefined || !want.includes(type(p))) errors.push(`${child} #${c} not under ${want}`);
      }
    };
    for (const t of ['IFCPROJECT', 'IFCSITE', 'IFCBUILDING'])
      if (counts[t] !== 1) errors.push(`${counts[t]} ${t}`);
    expectParent('IFCSITE', ['IFCPROJECT']);
    expectParent('IFCBUILDING', ['IFCSITE']);
    expectParent('IFCBUILDINGSTOREY', ['IFCBUILDING']);
    expectParent('IFCSPACE', ['IFCBUILDINGSTOREY']);

    // Containment: elements in storeys only, openings nowhere.
    const inside = new Map();
    for (const r of ids('IFCRELCONTAINEDINSPATIALSTRUCTURE').map(line))
      for (const e of refs(r.RelatedElements)) {
        if (inside.has(e)) errors.push(`#${e} contained twice`);
        inside.set(e, ref(r.RelatingStructure));
      }
    for (const t of ['IFCWALL', 'IFCDOOR', 'IFCWINDOW', 'IFCSLAB', 'IFCCOVERING'])
      for (const e of ids(t))
        if (!inside.has(e) || type(inside.get(e)) !== 'IFCBUILDINGSTOREY') errors.push(`${t} #${e} not in a storey`);
    for (const e of ids('IFCOPENINGELEMENT')) if (inside.has(e)) errors.push(`opening #${e} contained`);

    // Voids and fills: every opening voids a wall and holds one door / window.
    const voids = new Map(), fills = new Map(), filled = new Map();
    for (const r of ids('IFCRELVOIDSELEMENT').map(line)) voids.set(ref(r.RelatedOpeningElement), ref(r.RelatingBuildingElement));
    for (const r of ids('IFCRELFILLSELEMENT').map(line)) {
      fills.set(ref(r.RelatingOpeningElement), ref(r.RelatedBuildingElement));
      filled.set(ref(r.RelatedBuildingElement), ref(r.RelatingOpeningElement));
    }
    for (const o of ids('IFCOPENINGELEMENT')) {
      if (!voids.has(o) || type(voids.get(o)) !== 'IFCWALL') errors.push(`opening #${o} voids no wall`);
      if (!fills.has(o)) errors.push(`opening #${o} not filled`);
    }
    for (const t of ['IFCDOOR', 'IFCWINDOW'])
      for (const e of ids(t)) if (!filled.has(e)) errors.push(`${t} #${e} fills no opening`);

    // Quantities and property sets per product.
    const qto = new Map(), psets = new Map();
    for (const r of ids('IFCRELDEFINESBYPROPERTIES').map(line)) {
      const def = line(ref(r.RelatingPropertyDefinition));
      const values = {};
      if (def.Quantities) for (const q of refs(def.Quantities).map(line))
        values[ref(q.Name)] = Number(ref(q.LengthValue ?? q.AreaValue ?? q.VolumeValue));
      if (def.HasProperties) for (const p of refs(def.HasProperties).map(line))
        values[ref(p.Name)] = ref(p.NominalValue);
      for (const e of refs(r.RelatedObjects)) (def.Quantities ? qto : psets).set(e, { name: ref(def.Name), values });
    }

    // Materials: each wall's layer set usage, its total thickness.
    const layerThickness = new Map();
    for (const r of ids('IFCRELASSOCIATESMATERIAL').map(line)) {
      const usage = line(ref(r.RelatingMaterial));
      if (type(ref(r.RelatingMaterial)) !== 'IFCMATERIALLAYERSETUSAGE') continue;
      const set = line(ref(usage.ForLayerSet));
      const t = refs(set.MaterialLayers).map(line).reduce((s, l) => s + Number(ref(l.LayerThickness)), 0);
      for (const e of refs(r.RelatedObjects)) layerThickness.set(e, t);
    }
    for (const e of ids('IFCWALL')) if (!layerThickness.has(e)) errors.push(`IFCWALL #${e} has no material layer set usage`);

    // Wall joins: path connections between two walls, by their ends or path.
    const joins = new Map();
    const CONNECTION = ['ATSTART', 'ATEND', 'ATPATH', 'NOTDEFINED'];
    for (const r of ids('IFCRELCONNECTSPATHELEMENTS').map(line)) {
      const a = ref(r.RelatingElement), b = ref(r.RelatedElement);
      if (type(a) !== 'IFCWALL' || type(b) !== 'IFCWALL') errors.push(`path connection #${r.expressID} joins no two walls`);
      for (const c of [ref(r.RelatingConnectionType), ref(r.RelatedConnectionType)])
        if (!CONNECTION.includes(c)) errors.push(`path connection #${r.expressID}: type ${c}`);
      for (const e of [a, b]) joins.set(e, (joins.get(e) || 0) + 1);
    }

    // Styles: every representation item of a product's shape is styled.
    const styled = new Set(ids('IFCSTYLEDITEM').map((s) => ref(line(s).Item)));
    const unstyledItems = (e) => {
      const shape = ref(line(e).Representation);
      if (!shape) return 0;
      let n = 0;
      for (const rep of refs(line(shape).Representations).map(line))
        if (ref(rep.RepresentationIdentifier) === 'Body') n += refs(rep.Items).filter((i) => !styled.has(i)).length;
      return n;
    };

    // Space boundaries: a space against a bounding element, with a face
    // (IfcCurveBoundedPlane: outer area less the holes), summed per space and class.
    const boundaries = new Map();
    for (const r of ids('IFCRELSPACEBOUNDARY').map(line)) {
      const space = ref(r.RelatingSpace), el = ref(r.RelatedBuildingElement);
      const et = el ? type(el) : null;
      if (type(space) !== 'IFCSPACE') errors.push(`space boundary #${r.expressID}: relating #${space} is no space`);
      if (!BOUNDING.includes(et)) errors.push(`space boundary #${r.expressID}: bounds ${et}`);
      let area = 0;
      const geom = ref(r.ConnectionGeometry);
      if (geom) {
        const surf = ref(line(geom).SurfaceOnRelatingElement);
        if (type(surf) === 'IFCCURVEBOUNDEDPLANE') {
          const s = line(surf);
          const ring = (c) => refs(line(c).Points).map((p) => refs(line(p).Coordinates).map(Number));
          area = polylineArea(ring(ref(s.OuterBoundary))) - refs(s.InnerBoundaries).reduce((a, c) => a + polylineArea(ring(c)), 0);
        }
      }
      if (!(area > 0)) errors.push(`space boundary #${r.expressID} has no face`);
      if (!boundaries.has(space)) boundaries.set(space, { by_class: {}, elements: [] });
      const b = boundaries.get(space);
      const c = (b.by_class[et] ??= { count: 0, area: 0 });
      c.count += 1;
      c.area += area;
      if (el) b.elements.push(ref(line(el).Name));
    }

    // Geometry: products web-ifc streams, plus the spaces (streamed on request).
    const meshes = streamAll(api, id);
    for (const [e, p] of streamIds(api, id, ids('IFCSPACE'))) meshes.set(e, p);
    // GlobalIds unique over every rooted entity (products, relations, sets),
    // read from the file's text: an entity whose first attribute is a 22-character string.
    const rooted = [...fs.readFileSync(file, 'latin1').matchAll(/^#\d+=IFC\w+\('([0-9A-Za-z_$]{22})',/gm)].map((m) => m[1]);
    const rootedIds = new Set(rooted);
    if (rootedIds.size !== rooted.length) errors.push(`${rooted.length - rootedIds.size} duplicate GlobalIds among ${rooted.length} rooted entities`);
    counts.rooted = rooted.length;
    const globalIds = new Set();
    const elements = [];
    for (const t of PRODUCTS)
      for (const e of ids(t)) {
        const l = line(e);
        const pieces = meshes.get(e) || [];
        const out = { type: t, name: ref(l.Name), global_id: ref(l.GlobalId), triangles: triangles(pieces),
                      volume: volume(pieces), qto: qto.get(e)?.values ?? {}, qto_name: qto.get(e)?.name ?? null,
                      pset: psets.get(e)?.values ?? {} };
        if (globalIds.has(out.global_id)) errors.push(`duplicate GlobalId ${out.global_id}`);
        globalIds.add(out.global_id);
        if (!/^[0-9A-Za-z_$]{22}$/.test(out.global_id)) errors.push(`bad GlobalId ${out.global_id}`);
        if (!out.triangles) errors.push(`${t} ${out.name} has no geometry`);
        if (t === 'IFCDOOR' || t === 'IFCWINDOW') {
          out.overall_width = Number(ref(l.OverallWidth));
          out.overall_height = Number(ref(l.OverallHeight));
          if (Math.abs(out.overall_width - out.qto.Width) > 1e-3 || Math.abs(out.overall_height - out.qto.Height) > 1e-3)
            errors.push(`${t} ${out.name}: overall size differs from its quantities`);
        }
        if (out.qto_name !== QTO[t]) errors.push(`${t} ${out.name}: quantities ${out.qto_name}`);
        if (psets.get(e)?.name !== EVIDENCE_PSET) errors.push(`${t} ${out.name}: no ${EVIDENCE_PSET}`);
        out.unstyled_items = unstyledItems(e);
        if (out.unstyled_items) errors.push(`${t} ${out.name}: ${out.unstyled_items} body items without a style`);
        if (t === 'IFCWALL') {
          out.layer_thickness = layerThickness.get(e) ?? null;
          out.joins = joins.get(e) || 0;
        }
        if (t === 'IFCSPACE') {
          out.long_name = ref(l.LongName);
          out.boundaries = boundaries.get(e) ?? { by_class: {}, elements: [] };
        }
        elements.push(out);
      }
    const storeys = ids('IFCBUILDINGSTOREY').map((s) => ({ name: ref(line(s).Name), elevation: Number(ref(line(s).Elevation)),
      spaces: [...parent].filter(([c, p]) => p === s && type(c) === 'IFCSPACE').length,
      elements: [...inside].filter(([, p]) => p === s).length }));
    api.CloseModel(id);
    return { file, web_ifc_version: WEB_IFC_VERSION, counts, storeys, errors, elements };
  });
}

const file = process.argv[2];
if (!file) {
  console.error('usage: node scripts/check_ifc.mjs model.ifc');
  process.exit(2);
}
main(file).then((r) => {
  process.stdout.write(JSON.stringify(r, null, 1) + '\n');
  process.exit(r.errors.length ? 1 : 0);
}, (e) => {
  console.error(`check_ifc: ${e.message}`);
  process.exit(1);
});
