#include <algorithm>
#include <cmath>

#include "internal/model_walls.h"
#include "internal/wall_side.h"
#include "scan2bim/core/math.h"

namespace scan2bim::stages::internal {
namespace {

// A wall face as a segment of its plane's trace on the floor plan.
struct Face {
  int plane;
  Eigen::Vector2d n;  // horizontal unit normal, towards the observed side
  Eigen::Vector2d t;  // along the face: n rotated by +90 degrees
  double d;           // n . p = d
  double s0, s1;      // extent along t (robust)
  double bottom, top;
  SeenSide side;       // how n was decided to point to the seen side
  bool fixed = false;  // n may no longer flip (paired)
  double length() const { return s1 - s0; }
  void Flip() {
    n = -n;
    t = -t;
    d = -d;
    std::swap(s0, s1);
    s0 = -s0;
    s1 = -s1;
  }
  FaceLine Line() const { return {n, t, d, s0, s1, bottom, top}; }
};

// Points of the room strips on either side decide where a one-sided wall is
// not bound to be wrong: an origin vote, or a clear majority of strip points.
constexpr double kStrongPointShare = 0.85;
bool Decided(const SeenSide& s) {
  return s.source == SideSource::kOrigins ||
         (s.source == SideSource::kPoints && s.share >= kStrongPointShare);
}

Face MakeFace(const WorkingCloud& cloud, const Plane& p) {
  Face f;
  f.plane = p.id;
  f.n = Eigen::Vector2d(p.normal.x(), p.normal.y()).normalized();
  f.t = Eigen::Vector2d(-f.n.y(), f.n.x());
  f.d = f.n.dot(p.centroid.head<2>());
  std::vector<double> s;
  s.reserve(p.inliers.size());
  for (int32_t i : p.inliers) s.push_back(f.t.dot(cloud.points[i].head<2>().cast<double>()));
  std::sort(s.begin(), s.end());
  // Trim 0.5% at each end: stray points of a neighbouring surface.
  size_t k = s.size() / 200;
  f.s0 = s[k];
  f.s1 = s[s.size() - 1 - k];
  f.bottom = p.level_floor_z;
  f.top = p.level_ceiling_z;
  return f;
}

// A wall plane running past a floor (the facade of several storeys) is one
// wall per storey: cut it at each floor over it, the lower part ending at the
// ceiling under that floor.
std::vector<Face> SplitAtStoreys(const Face& f, const Plane& wall,
                                 const std::vector<Plane>& planes) {
  auto overlaps = [&](const Plane& s) {
    const double m = 0.5;
    return wall.min.x() <= s.max.x() + m && s.min.x() <= wall.max.x() + m &&
           wall.min.y() <= s.max.y() + m && s.min.y() <= wall.max.y() + m;
  };
  std::vector<double> floors;
  const double clearance = 1.8;  // a storey is at least a room high
  for (const Plane& s : planes)
    if (s.cls == PointClass::kFloor && overlaps(s) && s.centroid.z() > f.bottom + clearance &&
        s.centroid.z() < wall.max.z() - 0.5)
      floors.push_back(s.centroid.z());
  std::sort(floors.begin(), floors.end());
  std::vector<Face> out;
  double bottom = f.bottom;
  for (double z : floors) {
    if (z - bottom < clearance) continue;
    double ceiling = z;  // the ceiling under this floor, else the floor itself
    for (const Plane& s : planes)
      if (s.cls == PointClass::kCeiling && overlaps(s) && s.centroid.z() < z &&
          s.centroid.z() > z - 1.0)
        ceiling = std::min(ceiling, s.centroid.z());
    Face lower = f;
    lower.bottom = bottom;
    lower.top = ceiling;
    out.push_back(lower);
    bottom = z;
  }
  Face upper = f;
  upper.bottom = bottom;
  if (bottom > f.bottom) {
    // The top storey's ceiling over this wall.
    double top = wall.max.z();
    for (const Plane& s : planes)
      if (s.cls == PointClass::kCeiling && overlaps(s) && s.centroid.z() > bottom + clearance)
        top = std::max(top, s.centroid.z());
    upper.top = std::min(std::max(f.top, bottom + clearance), top);
  }
  out.push_back(upper);
  return out;
}

// Distance of p from the segment's line and its parameter along it.
double AlongAxis(const Wall& w, const Eigen::Vector2d& p, double* dist) {
  Eigen::Vector2d u = (w.end - w.start).normalized();
  Eigen::Vector2d d = p - w.start;
  *dist = std::abs(u.x() * d.y() - u.y() * d.x());
  return u.dot(d);
}

// BIM walls run between junctions: a wall that another wall's end meets in
// its interior (a T-junction) is split there, so each piece bounds one side
// of the rooms it separates.
std::vector<Wall> SplitAtJunctions(const std::vector<Wall>& walls, const ModelOptions& o) {
  std::vector<Wall> out;
  for (size_t i = 0; i < walls.size(); ++i) {
    const Wall& w = walls[i];
    std::vector<double> cuts;
    for (size_t j = 0; j < walls.size(); ++j) {
      if (j == i) continue;
      for (const Eigen::Vector2d& e : {walls[j].start, walls[j].end}) {
        double dist, s = AlongAxis(w, e, &dist);
        // Joined ends lie exactly on this axis; keep pieces longer than a join.
        if (dist < 1e-6 && s > o.join_distance_m && s < w.length() - o.join_distance_m)
          cuts.push_back(s);
      }
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-6; }),
               cuts.end());
    const Eigen::Vector2d u = (w.end - w.start).normalized();
    double prev = 0;
    cuts.push_back(w.length());
    for (double c : cuts) {
      Wall piece = w;
      piece.start = w.start + prev * u;
      piece.end = w.start + c * u;
      out.push_back(piece);
      prev = c;
    }
  }
  return out;
}

// Turns every face's normal towards the free space it was seen from.
void OrientFaces(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                 const WallContext& ctx, const ModelOptions& o, std::vector<Face>* faces) {
  std::vector<const Plane*> by_id;
  for (const Plane& p : planes) {
    if (p.id < 0) continue;
    if (size_t(p.id) >= by_id.size()) by_id.resize(p.id + 1, nullptr);
    by_id[p.id] = &p;
  }
  for (Face& f : *faces) {
    f.side = DecideSeenSide(cloud, ctx.grid, by_id[f.plane]->inliers, ctx.wall_point, f.Line(),
                            ctx.centre, o);
    if (f.side.sign < 0) {
      f.Flip();
      f.side.sign = 1;
    }
  }
}

// Can B be the back face of the wall whose front is A? Returns the depth of B
// behind A, and whether A (not yet fixed, weakly decided) or B must flip for
// their free sides to face away from each other; NaN when they cannot pair.
double PairDepth(const Face& A, const Face& B, double cos_pair, const ModelOptions& o, bool* flip_a,
                 bool* flip_b) {
  const double nn = A.n.dot(B.n);
  if (std::abs(nn) < cos_pair) return std::nan("");
  if (std::min(A.top, B.top) - std::max(A.bottom, B.bottom) < 0.5 * (A.top - A.bottom))
    return std::nan("");  // another storey
  const Eigen::Vector2d cb = B.d * B.n + 0.5 * (B.s0 + B.s1) * B.t;
  double depth = A.d - A.n.dot(cb);
  *flip_a = depth < 0;
  if (*flip_a && (A.fixed || Decided(A.side))) return std::nan("");
  // B's free side must face away from A's.
  *flip_b = (*flip_a ? -nn : nn) > 0;
  if (*flip_b && Decided(B.side)) return std::nan("");
  depth = std::abs(depth);
  if (depth < o.min_wall_thickness_m || depth > o.max_wall_thickness_m) return std::nan("");
  return depth;
}

// B's extent along A's axis (B's t runs the other way).
std::pair<double, double> ExtentAlong(const Face& A, const Face& B) {
  double b0 = A.t.dot(B.d * B.n + B.s0 * B.t), b1 = A.t.dot(B.d * B.n + B.s1 * B.t);
  if (b0 > b1) std::swap(b0, b1);
  return {b0, b1};
}

// The unused faces paired with A as its wall's other face (facing away at a
// plausible depth, overlapping enough), flipped to face out and marked used;
// *thickness gets each pair's depth.
std::vector<size_t> PairFaces(size_t a, const ModelOptions& o, std::vector<Face>* faces,
                              std::vector<bool>* used, std::vector<double>* thickness) {
  const double cos_pair = std::cos(o.pair_angle_deg * kDeg);
  Face& A = (*faces)[a];
  std::vector<size_t> partners;
  for (size_t b = 0; b < faces->size(); ++b) {
    if ((*used)[b]) continue;
    Face& B = (*faces)[b];
    bool flip_a = false, flip_b = false;
    const double depth = PairDepth(A, B, cos_pair, o, &flip_a, &flip_b);
    if (std::isnan(depth)) continue;
    const auto [b0, b1] = ExtentAlong(A, B);
    const double overlap = std::min(A.s1, b1) - std::max(A.s0, b0);
    if (overlap < o.pair_min_overlap_ratio * std::min(A.length(), B.length())) continue;
    if (flip_a) A.Flip();
    if (flip_b) B.Flip();
    A.fixed = B.fixed = true;
    (*used)[b] = true;
    partners.push_back(b);
    thickness->push_back(depth);
  }
  return partners;
}

// The wall of face A and its partners: axis behind A's face at half the
// (median measured, else default) thickness, spanning every face.
Wall WallOfFaces(const Face& A, const std::vector<Face>& faces, const std::vector<size_t>& partners,
                 std::vector<double> thickness, const ModelOptions& o) {
  Wall w;
  w.face_plane = A.plane;
  w.planes.push_back(A.plane);
  for (size_t b : partners) {
    if (w.other_plane < 0) w.other_plane = faces[b].plane;
    w.planes.push_back(faces[b].plane);
  }
  double s0 = A.s0, s1 = A.s1;
  for (size_t b : partners) {
    const auto [b0, b1] = ExtentAlong(A, faces[b]);
    s0 = std::min(s0, b0);
    s1 = std::max(s1, b1);
  }
  if (!thickness.empty()) {
    std::nth_element(thickness.begin(), thickness.begin() + thickness.size() / 2, thickness.end());
    w.thickness_m = thickness[thickness.size() / 2];
    w.thickness_measured = true;
  } else {
    w.thickness_m = o.default_wall_thickness_m;
  }
  const double axis_d = A.d - 0.5 * w.thickness_m;  // mid-thickness, behind the face
  w.normal = A.n;
  w.start = axis_d * A.n + s0 * A.t;
  w.end = axis_d * A.n + s1 * A.t;
  w.bottom_z = A.bottom;
  w.top_z = A.top;
  return w;
}

// Face length: the axis less half of each wall it meets at its ends.
void SetFaceLengths(std::vector<Wall>* walls) {
  for (Wall& w : *walls) {
    w.face_length_m = w.length();
    for (const Eigen::Vector2d& e : {w.start, w.end}) {
      for (const Wall& other : *walls) {
        if (&other == &w) continue;
        double dist, s = AlongAxis(other, e, &dist);
        if (dist < 1e-6 && s > -1e-6 && s < other.length() + 1e-6) {
          w.face_length_m -= 0.5 * other.thickness_m;
          break;
        }
      }
    }
  }
}

}  // namespace

std::vector<Wall> BuildWalls(const WorkingCloud& cloud, const std::vector<Plane>& planes,
                             const ModelOptions& o) {
  std::vector<Face> faces;
  for (const Plane& p : planes)
    if (p.cls == PointClass::kWall && p.inliers.size() >= 3)
      for (const Face& f : SplitAtStoreys(MakeFace(cloud, p), p, planes)) faces.push_back(f);
  if (faces.empty()) return {};
  const WallContext ctx(cloud, planes);
  OrientFaces(cloud, planes, ctx, o, &faces);
  // Longest faces first: a long corridor face absorbs the room faces behind it.
  std::stable_sort(faces.begin(), faces.end(),
                   [](const Face& a, const Face& b) { return a.length() > b.length(); });
  std::vector<bool> used(faces.size(), false);
  std::vector<Wall> walls;
  for (size_t a = 0; a < faces.size(); ++a) {
    if (used[a]) continue;
    used[a] = true;
    std::vector<double> thickness;
    const std::vector<size_t> partners = PairFaces(a, o, &faces, &used, &thickness);
    walls.push_back(WallOfFaces(faces[a], faces, partners, thickness, o));
  }
  JoinWalls(ctx, o, &walls);
  walls.erase(
      std::remove_if(walls.begin(), walls.end(), [](const Wall& w) { return w.length() < 1e-3; }),
      walls.end());
  walls = SplitAtJunctions(walls, o);
  SetFaceLengths(&walls);
  return walls;
}

}  // namespace scan2bim::stages::internal
