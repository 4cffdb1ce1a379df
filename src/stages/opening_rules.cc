// The doorway / window rules of paper 000 §4.4 applied to a fitted
// candidate rectangle: its class by size, the tests a window must pass, and
// the opening made of it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "internal/openings_fit.h"
#include "internal/openings_raster.h"
#include "internal/openings_windows.h"

namespace scan2bim::stages::internal {
namespace {

// Sides of a window that wall (its alpha shape) must close: two (a window
// in a corner or under the eaves has wall on two sides only).
constexpr int kWindowMinClosedSides = 2;

// The cells wholly inside a fitted rectangle; cells and leafed count them
// and those holding a leaf.
struct InnerCells {
  int iu0, iu1, iv0, iv1;
  int cells = 0, leafed = 0;
};

// False when no cell lies wholly inside.
bool CellsInside(const WallRaster& r, const FittedRect& f, InnerCells* in) {
  const double cell = r.cell;
  in->iu0 = std::max(0, static_cast<int>(std::ceil((f.ul - r.u0) / cell)));
  in->iu1 = std::min(r.nu - 1, static_cast<int>(std::floor((f.ur - r.u0) / cell)) - 1);
  in->iv0 = std::max(0, static_cast<int>(std::ceil((f.vb - r.floor_z) / cell)));
  in->iv1 = std::min(r.nv - 1, static_cast<int>(std::floor((f.vt - r.floor_z) / cell)) - 1);
  if (in->iu1 < in->iu0 || in->iv1 < in->iv0) return false;
  for (int iv = in->iv0; iv <= in->iv1; ++iv)
    for (int iu = in->iu0; iu <= in->iu1; ++iu) {
      ++in->cells;
      in->leafed += r.leaf[r.Index(iu, iv)] > 0;
    }
  return true;
}

// Door or window by size alone (neither: no opening).
struct SizeClass {
  bool door, window;
};

SizeClass BySize(const FittedRect& f, const OpeningOptions& o) {
  const double w = f.Width(), h = f.Height(), b = f.Bottom();
  SizeClass s;
  s.door = b <= o.door_floor_contact_m && h >= o.door_min_height_m && h <= o.door_max_height_m &&
           w >= o.door_min_width_m && w <= o.door_max_width_m;
  const double top_needed = std::min(0.5 * (f.ceiling_z - f.floor_z), o.window_min_top_m);
  s.window = !s.door && b > o.door_floor_contact_m && w >= o.window_min_width_m &&
             h >= o.window_min_height_m && f.vt - f.floor_z > top_needed;
  return s;
}

bool FewClosed(const std::array<bool, 4>& closed) {
  return std::count(closed.begin(), closed.end(), true) < kWindowMinClosedSides;
}

// Why a window by size is none, nullptr when it stands. A window is a hole
// in the wall: a glimpse through a doorway past what hides its foot, with no
// wall seen beside, above or below it, is none. One as high and wide as a
// doorway may be a doorway's upper part seen past its own open leaf
// (AttachDoorLeaves decides, as below).
const char* NoWindowReason(const WallRaster& r, const FittedRect& f, const WindowCells& win,
                           const std::array<bool, 4>& closed, const OpeningOptions& o) {
  const double w = f.Width();
  const bool door_like = f.vt - f.floor_z >= o.door_min_height_m &&
                         f.vt - f.floor_z <= o.door_max_height_m && w >= o.door_min_width_m &&
                         w <= o.door_max_width_m;
  if (FewClosed(closed) && !door_like) return "window with fewer than two closed sides";
  if (NoWindow(r, win, closed, o)) return "no window (covered, no lintel or open jamb)";
  return nullptr;
}

// How far below a window's lower edge furniture may explain it (below).
constexpr double kSillEvidenceM = 0.3;

// A window's sill neither wall closes nor a shadow explains (furniture below
// it), or one of a window closed on fewer than two sides, is unknown: the
// opening may be a doorway whose foot nobody saw (see AttachDoorLeaves), so
// the bottom edge's uncertainty (*sigma_bottom) reaches the floor.
void WidenUnknownSill(const WallRaster& r, const CellRect& c, const FittedRect& f,
                      const std::array<bool, 4>& closed, const OpeningOptions& o,
                      double* sigma_bottom) {
  const double b = f.Bottom();
  if (FewClosed(closed)) *sigma_bottom = std::max(*sigma_bottom, b);
  if (!closed[2] && c.iv0 > 0) {
    // A column's sill is explained by something standing before the wall
    // just below it: a shadow cast on the face, or points within the wall's
    // depth in front of it (the back of a couch or sideboard parallel to the
    // wall, which casts no shadow: NoShadowPlanes), in the rows down to
    // kSillEvidenceM below.
    const int lo = std::max(0, c.iv0 - static_cast<int>(std::ceil(kSillEvidenceM / r.cell)));
    int explained = 0;
    for (int iu = c.iu0; iu <= c.iu1; ++iu)
      for (int iv = c.iv0 - 1; iv >= lo; --iv)
        if (r.shadow[r.Index(iu, iv)] > 0 || r.cover[r.Index(iu, iv)] > 0) {
          ++explained;
          break;
        }
    // ... anywhere down to the floor.
    if (explained < o.opening_enclosed_ratio * (c.iu1 - c.iu0 + 1))
      *sigma_bottom = std::max(*sigma_bottom, b);
  }
}

Opening MakeOpening(const WallRaster& r, const Plane& wall, const FittedRect& f,
                    const InnerCells& in, bool door, const WindowCells* win,
                    const OpeningOptions& o) {
  Opening op;
  op.cls = door ? PointClass::kDoor : PointClass::kWindow;
  op.host_plane = wall.id;
  op.center = r.ToWorld(0.5 * (f.ul + f.ur), 0.5 * (f.vb + f.vt));
  op.width_m = f.Width();
  op.height_m = f.Height();
  op.bottom_m = f.Bottom();
  op.state = door && in.leafed >= o.door_closed_min_ratio * in.cells ? "closed" : "open";
  if (win) op.parts = WindowPanes(r, *win, o);
  return op;
}

// Fits the grown rectangle c and applies the rules; *why gets the rule that
// rejected it.
bool FitRect(const WallRaster& r, const Plane& wall, const CellRect& c,
             const std::array<bool, 4>& closed, const OpeningOptions& o, Opening* out,
             std::array<double, 4>* sigma_m, const char** why) {
  const FittedRect f = FitEdges(r, c, o);
  if (sigma_m) *sigma_m = f.sigma;
  *why = "empty fit";
  if (!(f.Width() > 0 && f.Height() > 0)) return false;
  InnerCells in{};
  if (!CellsInside(r, f, &in)) return false;
  *why = "wall points inside";
  if (!FewWallPoints(r, in.iu0, in.iu1, in.iv0, in.iv1, o)) return false;
  const SizeClass size = BySize(f, o);
  *why = "size";
  if (!size.door && !size.window) return false;
  const WindowCells win{in.iu0, in.iu1, in.iv0, in.iv1, f.ul, f.ur, f.vt, f.ceiling_z};
  if (size.window) {
    if (const char* no = NoWindowReason(r, f, win, closed, o)) {
      *why = no;
      return false;
    }
    if (sigma_m) WidenUnknownSill(r, c, f, closed, o, &(*sigma_m)[2]);
  }
  *out = MakeOpening(r, wall, f, in, size.door, size.window ? &win : nullptr, o);
  return true;
}

}  // namespace

bool FitOpening(const WallRaster& r, const Plane& wall, CellRect c, const OpeningOptions& o,
                Opening* out, std::array<double, 4>* sigma_m, std::string* why) {
  const GrownRect g = GrowRect(r, c, o);
  const char* reason = "";
  const bool ok = FitRect(r, wall, g.rect, g.closed, o, out, sigma_m, &reason);
  if (why) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "grown u %.2f..%.2f v %.2f..%.2f closed %d%d%d%d: %s",
                  r.U(g.rect.iu0), r.U(g.rect.iu1 + 1), r.V(g.rect.iv0), r.V(g.rect.iv1 + 1),
                  g.closed[0], g.closed[1], g.closed[2], g.closed[3], ok ? "kept" : reason);
    *why = buf;
  }
  return ok;
}

}  // namespace scan2bim::stages::internal
