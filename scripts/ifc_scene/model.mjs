// IFC attributes and relations read through web-ifc: length unit, storeys,
// containment and aggregation, openings (voids / fills), door and window sizes.
import W from './web_ifc.mjs';

const ref = (x) => (x && typeof x === 'object' && 'value' in x ? x.value : x);
const refs = (a) => (Array.isArray(a) ? a.map(ref) : []);
const text = (x) => {
  const v = ref(x);
  return v === undefined || v === null ? '' : String(v);
};

export class IfcModel {
  constructor(api, modelID) {
    this.api = api;
    this.id = modelID;
    this.scale = this.lengthScale();
  }

  ids(type) {
    const v = this.api.GetLineIDsWithType(this.id, type);
    const out = [];
    for (let i = 0; i < v.size(); ++i) out.push(v.get(i));
    return out;
  }
  line(eid) { return this.api.GetLine(this.id, eid); }
  typeName(eid) { return this.api.GetNameFromTypeCode(this.api.GetLineType(this.id, eid)); }

  // Metres per IFC length unit (for attributes; web-ifc scales geometry itself).
  lengthScale() {
    const prefixes = { MILLI: 1e-3, CENTI: 1e-2, DECI: 1e-1, KILO: 1e3 };
    for (const pid of this.ids(W.IFCPROJECT)) {
      const units = this.line(pid).UnitsInContext;
      if (!units) continue;
      for (const uid of refs(this.line(ref(units)).Units)) {
        const u = this.line(uid);
        if (ref(u.UnitType) !== 'LENGTHUNIT') continue;
        if (ref(u.Name) === 'METRE') return prefixes[ref(u.Prefix)] ?? 1;  // IfcSIUnit
        if (u.ConversionFactor) {  // IfcConversionBasedUnit, e.g. foot
          const mwu = this.line(ref(u.ConversionFactor));
          const base = mwu.UnitComponent ? this.line(ref(mwu.UnitComponent)) : null;
          const baseScale = base && ref(base.Name) === 'METRE' ? prefixes[ref(base.Prefix)] ?? 1 : 1;
          return Number(ref(mwu.ValueComponent)) * baseScale;
        }
      }
    }
    return 1;
  }

  // Child -> parent of IfcRelAggregates / IfcRelNests (parts of walls, windows, roofs, storeys).
  aggregation() {
    const parent = new Map();
    for (const type of [W.IFCRELAGGREGATES, W.IFCRELNESTS])
      for (const rid of this.ids(type)) {
        const r = this.line(rid);
        for (const c of refs(r.RelatedObjects)) parent.set(c, ref(r.RelatingObject));
      }
    return parent;
  }

  // Element -> spatial structure (storey, space, building, site).
  containment() {
    const inside = new Map();
    for (const rid of this.ids(W.IFCRELCONTAINEDINSPATIALSTRUCTURE)) {
      const r = this.line(rid);
      for (const e of refs(r.RelatedElements)) inside.set(e, ref(r.RelatingStructure));
    }
    return inside;
  }

  // Storeys sorted by elevation: {eid, name, global_id, elevation} (metres).
  storeys() {
    const out = this.ids(W.IFCBUILDINGSTOREY).map((eid) => {
      const l = this.line(eid);
      let z = ref(l.Elevation);
      z = z === undefined || z === null ? null : Number(z) * this.scale;
      const placed = this.placementZ(ref(l.ObjectPlacement));
      return { eid, name: text(l.Name), global_id: text(l.GlobalId),
               elevation: placed ?? z ?? 0 };
    });
    out.sort((a, b) => a.elevation - b.elevation || a.eid - b.eid);
    return out;
  }

  // Absolute height of a placement in metres (GetWorldTransformMatrix is z-up,
  // column-major, in file units).
  placementZ(pid) {
    if (!pid) return null;
    try {
      const m = this.api.GetWorldTransformMatrix(this.id, pid);
      return Array.isArray(m) && m.length === 16 && Number.isFinite(m[14]) ? m[14] * this.scale : null;
    } catch (e) {
      return null;
    }
  }

  // Opening -> host element (IfcRelVoidsElement), filling element -> opening (IfcRelFillsElement).
  openings() {
    const host = new Map(), fill = new Map();
    for (const rid of this.ids(W.IFCRELVOIDSELEMENT)) {
      const r = this.line(rid);
      host.set(ref(r.RelatedOpeningElement), ref(r.RelatingBuildingElement));
    }
    for (const rid of this.ids(W.IFCRELFILLSELEMENT)) {
      const r = this.line(rid);
      fill.set(ref(r.RelatedBuildingElement), ref(r.RelatingOpeningElement));
    }
    return { host, fill };
  }

  // Element -> {property name: value} of the property set called `name`
  // (IfcRelDefinesByProperties -> IfcPropertySet of IfcPropertySingleValue).
  propertySet(name) {
    const out = new Map();
    for (const rid of this.ids(W.IFCRELDEFINESBYPROPERTIES)) {
      const r = this.line(rid);
      const def = this.line(ref(r.RelatingPropertyDefinition));
      if (!def || !def.HasProperties || text(def.Name) !== name) continue;
      const values = {};
      for (const pid of refs(def.HasProperties)) {
        const p = this.line(pid);
        if (p && p.NominalValue) values[text(p.Name)] = ref(p.NominalValue);
      }
      for (const e of refs(r.RelatedObjects)) out.set(e, values);
    }
    return out;
  }

  // Name, GlobalId, PredefinedType and, for doors / windows, OverallWidth / OverallHeight in metres.
  attributes(eid) {
    const l = this.line(eid);
    const size = (x) => {
      const v = ref(x);
      return v === undefined || v === null ? null : Number(v) * this.scale;
    };
    return { name: text(l.Name), long_name: text(l.LongName), global_id: text(l.GlobalId),
             predefined: text(l.PredefinedType), overall_width: size(l.OverallWidth),
             overall_height: size(l.OverallHeight) };
  }
}
