// IFC product -> scan2bim class (PointClass codes: 0 other, 1 floor, 2 ceiling,
// 3 wall, 4 door, 5 window), per triangle where the class depends on the face
// direction (slabs, roofs), and which triangles are invisible glass.

export const CLASS = { other: 0, floor: 1, ceiling: 2, wall: 3, door: 4, window: 5 };
export const CLASS_NAMES = ['other', 'floor', 'ceiling', 'wall', 'door', 'window'];

const WALLS = new Set(['IfcWall', 'IfcWallStandardCase', 'IfcWallElementedCase']);
// Faces steeper than these count as up / down: floors are near horizontal,
// ceilings include sloped roof undersides (up to ~84 deg from horizontal).
const FLOOR_MIN_NZ = 0.7;
const CEILING_MAX_NZ = -0.1;
const SLAB_CEILING_MAX_NZ = -0.7;

export const isDoor = (ifcClass) => ifcClass === 'IfcDoor' || ifcClass === 'IfcDoorStandardCase';
export const isWindow = (ifcClass) => ifcClass === 'IfcWindow' || ifcClass === 'IfcWindowStandardCase';

// Role of a product from its class, predefined type and aggregation ancestors
// (a list of {ifc_class, predefined}, nearest first):
//   wall, door, window, curtain_frame, glass, slab, roof, ceiling, flooring, other.
export function productRole(ifcClass, predefined, ancestors) {
  const up = ancestors.map((a) => a.ifc_class);
  if (WALLS.has(ifcClass)) return 'wall';
  if (isDoor(ifcClass) || up.some(isDoor)) return 'door';
  if (isWindow(ifcClass) || up.some(isWindow)) return 'window';
  if (ifcClass === 'IfcCurtainWall' || up.includes('IfcCurtainWall'))
    return ifcClass === 'IfcPlate' ? 'glass' : 'curtain_frame';
  if (ifcClass === 'IfcRoof' || up.includes('IfcRoof')) return 'roof';
  if (ifcClass === 'IfcSlab') return predefined === 'ROOF' ? 'roof' : 'slab';
  if (ifcClass === 'IfcCovering') {
    if (predefined === 'CEILING') return 'ceiling';
    if (predefined === 'FLOORING') return 'flooring';
  }
  return 'other';
}

// Main class of a role (the product's "class" in the scene file).
export function roleClass(role) {
  switch (role) {
    case 'wall': case 'curtain_frame': return 'wall';
    case 'door': return 'door';
    case 'window': return 'window';
    case 'slab': case 'flooring': return 'floor';
    case 'roof': case 'ceiling': return 'ceiling';
    default: return 'other';
  }
}

// True when a placed geometry of this role and alpha is glass (dropped).
// Frames (IfcMember, curtain-wall frames) stay even when their style is
// translucent: a mullion is seen by the scanner.
export function isGlass(role, ifcClass, alpha) {
  if (role === 'glass') return true;
  if (ifcClass === 'IfcMember' || role === 'curtain_frame') return false;
  return alpha < 0.999;
}

// Class code of one triangle with unit normal n (z up).
export function triangleClass(role, n) {
  const nz = n[2];
  switch (role) {
    case 'wall': case 'curtain_frame': return CLASS.wall;
    case 'door': return CLASS.door;
    case 'window': return CLASS.window;
    case 'ceiling': return CLASS.ceiling;
    case 'slab':
      if (nz > FLOOR_MIN_NZ) return CLASS.floor;
      return nz < SLAB_CEILING_MAX_NZ ? CLASS.ceiling : CLASS.other;
    case 'flooring': return nz > FLOOR_MIN_NZ ? CLASS.floor : CLASS.other;
    case 'roof': return nz < CEILING_MAX_NZ ? CLASS.ceiling : CLASS.other;
    default: return CLASS.other;
  }
}
