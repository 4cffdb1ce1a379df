// Candidate rectangles of one wall raster: the seen-through parts of its
// gaps, joined across frame bars and shadows, and the blind doorways of
// walls nobody's line of sight reached (paper 000 §4.3).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "internal/openings_fit.h"
#include "internal/openings_raster.h"
#include "internal/openings_windows.h"

namespace scan2bim::stages::internal {
namespace {

// Components of the cells where cand is set; comp gets their ids. Cells up
// to reach apart in a row or a column join when the cells between are gap
// cells too (reach 1: 8-connected): rays seen through a far wall cross it a
// sample spacing apart, every second cell, not side by side.
int Components(const WallRaster& r, const std::vector<char>& cand, std::vector<int>* comp,
               std::vector<CellRect>* rects, int reach = 1) {
  comp->assign(cand.size(), -1);
  std::vector<int> stack;
  int n = 0;
  for (size_t s = 0; s < cand.size(); ++s) {
    if (!cand[s] || (*comp)[s] >= 0) continue;
    CellRect c{r.nu, -1, r.nv, -1, 0};
    stack = {static_cast<int>(s)};
    (*comp)[s] = n;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int iu = i % r.nu, iv = i / r.nu;
      c.iu0 = std::min(c.iu0, iu), c.iu1 = std::max(c.iu1, iu);
      c.iv0 = std::min(c.iv0, iv), c.iv1 = std::max(c.iv1, iv);
      c.support += r.through[i];
      for (int dv = -reach; dv <= reach; ++dv)
        for (int du = -reach; du <= reach; ++du) {
          const int ju = iu + du, jv = iv + dv;
          if (ju < 0 || ju >= r.nu || jv < 0 || jv >= r.nv) continue;
          const int j = r.Index(ju, jv);
          if (!cand[j] || (*comp)[j] >= 0) continue;
          const bool near = std::abs(du) <= 1 && std::abs(dv) <= 1;
          if (!near && du != 0 && dv != 0) continue;  // skips along a row or column only
          if (near || r.gap[r.Index(iu + du / 2, iv + dv / 2)]) (*comp)[j] = n, stack.push_back(j);
        }
    }
    if (rects) rects->push_back(c);
    ++n;
  }
  return n;
}

// Wall face between two parts of a gap side by side (or one above the
// other): a column (row) of the cells between them mostly covered by the
// wall's alpha shape (samples: or holding wall points, for parts grown over
// dark cells, where a pier may be sampled a column at a time). A sparsely
// sampled wall between two windows is as free of points as a frame bar, but
// its alpha shape covers it.
bool FaceBetween(const WallRaster& r, const CellRect& a, const CellRect& b, const OpeningOptions& o,
                 bool samples) {
  auto face = [&](int iu, int iv) {
    const int i = r.Index(iu, iv);
    return samples ? r.OnFace(i) : !r.gap[i];
  };
  const CellRect& l = a.iu1 < b.iu0 ? a : b;
  const CellRect& h = a.iu1 < b.iu0 ? b : a;
  const int v0 = std::max(a.iv0, b.iv0), v1 = std::min(a.iv1, b.iv1);
  if (l.iu1 < h.iu0 && v0 <= v1)
    for (int iu = l.iu1 + 1; iu < h.iu0; ++iu) {
      int n = 0;
      for (int iv = v0; iv <= v1; ++iv) n += face(iu, iv);
      if (n >= o.opening_enclosed_ratio * (v1 - v0 + 1)) return true;
    }
  const CellRect& lo = a.iv1 < b.iv0 ? a : b;
  const CellRect& hi = a.iv1 < b.iv0 ? b : a;
  const int u0 = std::max(a.iu0, b.iu0), u1 = std::min(a.iu1, b.iu1);
  if (lo.iv1 < hi.iv0 && u0 <= u1)
    for (int iv = lo.iv1 + 1; iv < hi.iv0; ++iv) {
      int n = 0;
      for (int iu = u0; iu <= u1; ++iu) n += face(iu, iv);
      if (n >= o.opening_enclosed_ratio * (u1 - u0 + 1)) return true;
    }
  return false;
}

// Whether any ray crossed this wall or was stopped in front of it.
bool HasRays(const WallRaster& r) {
  return std::any_of(r.through.begin(), r.through.end(), [](int32_t c) { return c; }) ||
         std::any_of(r.shadow.begin(), r.shadow.end(), [](int32_t c) { return c; });
}

int CellCount(const CellRect& c) { return (c.iu1 - c.iu0 + 1) * (c.iv1 - c.iv0 + 1); }

// Cells of c set in `set`.
int CountSet(const WallRaster& r, const CellRect& c, const std::vector<char>& set) {
  int n = 0;
  for (int iv = c.iv0; iv <= c.iv1; ++iv)
    for (int iu = c.iu0; iu <= c.iu1; ++iu) n += set[r.Index(iu, iv)] != 0;
  return n;
}

// The cells candidates are made of: the seen-through cells of the gaps (all
// gap cells on a wall without ray evidence), with the dark cells added to
// them (a window onto the sky).
struct SeenCells {
  std::vector<int> gap_comp;  // each cell's gap component, -1 outside the gaps
  std::vector<char> cand, dark;
};

SeenCells SeenGapCells(const WallRaster& r, bool rays, int min_seen, const OpeningOptions& o) {
  SeenCells s;
  Components(r, r.gap, &s.gap_comp, nullptr);
  s.cand.resize(r.gap.size());
  // Seen through: rays crossed the face there, not just the noise tail of
  // those ending on it (a depth camera puts a few of a poster's points behind).
  for (size_t i = 0; i < s.cand.size(); ++i)
    s.cand[i] =
        r.gap[i] &&
        (!rays || (r.through[i] > 0 && r.through[i] >= o.opening_through_min_ratio * r.face[i]));
  s.dark.assign(s.cand.size(), 0);
  if (rays && r.sky_rays) AddDarkCells(r, s.gap_comp, min_seen, &s.cand, &s.dark);
  return s;
}

// Parts of the gaps: the components of the seen cells, each with its gap
// (host, -1: none) and whether it grew over dark cells (sky).
struct Parts {
  std::vector<CellRect> rects;
  std::vector<int> host;
  std::vector<char> sky;
  void Erase(size_t k) {
    rects.erase(rects.begin() + k);
    host.erase(host.begin() + k);
    sky.erase(sky.begin() + k);
  }
};

Parts PartsOf(const WallRaster& r, const SeenCells& s, const OpeningOptions& o) {
  std::vector<int> seen_comp;
  std::vector<CellRect> comp_rects;
  const int reach = std::max(1, static_cast<int>(std::ceil(o.opening_alpha_radius_m / r.cell)));
  Components(r, s.cand, &seen_comp, &comp_rects, reach);
  std::vector<int> comp_host(comp_rects.size(), -1);
  for (size_t i = 0; i < s.cand.size(); ++i)
    if (seen_comp[i] >= 0) comp_host[seen_comp[i]] = s.gap_comp[i];
  // Only parts grown over dark cells may span piers.
  std::vector<char> grown(comp_rects.size(), 0);
  for (size_t i = 0; i < s.cand.size(); ++i)
    if (seen_comp[i] >= 0 && s.dark[i]) grown[seen_comp[i]] = 1;
  Parts p;
  for (size_t k = 0; k < comp_rects.size(); ++k)
    for (const CellRect& c :
         grown[k] ? SplitAtFace(r, comp_rects[k], o) : std::vector<CellRect>{comp_rects[k]}) {
      p.rects.push_back(c);
      p.host.push_back(comp_host[k]);
      p.sky.push_back(grown[k]);
    }
  return p;
}

// A component's cells may reach a little into the wall around it (jagged
// boundary): border strips mostly of wall points (`wall`) are trimmed off.
CellRect TrimWalled(const WallRaster& r, const std::vector<char>& wall, const OpeningOptions& o,
                    CellRect c) {
  auto strip_walled = [&](int u0, int u1, int v0, int v1) {
    const CellRect sc{u0, u1, v0, v1, 0};
    return CountSet(r, sc, wall) >= o.opening_enclosed_ratio * CellCount(sc);
  };
  for (bool again = true; again && c.iu0 < c.iu1 && c.iv0 < c.iv1;) {
    again = false;
    if (strip_walled(c.iu0, c.iu0, c.iv0, c.iv1)) ++c.iu0, again = true;
    if (c.iu0 < c.iu1 && strip_walled(c.iu1, c.iu1, c.iv0, c.iv1)) --c.iu1, again = true;
    if (c.iv0 < c.iv1 && strip_walled(c.iu0, c.iu1, c.iv0, c.iv0)) ++c.iv0, again = true;
    if (c.iv0 < c.iv1 && strip_walled(c.iu0, c.iu1, c.iv1, c.iv1)) --c.iv1, again = true;
  }
  return c;
}

// Trims every part; drops those left with fewer than min_seen seen cells.
void TrimParts(const WallRaster& r, const std::vector<char>& cand, const std::vector<char>& wall,
               int min_seen, const OpeningOptions& o, Parts* p) {
  for (size_t k = p->rects.size(); k-- > 0;) {
    p->rects[k] = TrimWalled(r, wall, o, p->rects[k]);
    if (CountSet(r, p->rects[k], cand) < min_seen) p->Erase(k);
  }
}

// Joins two parts of one gap, not across wall face between them, while
// their common rectangle (trimmed) stays nearly free of wall points and
// mostly seen through; repeats until no pair joins.
void JoinParts(const WallRaster& r, const std::vector<char>& cand, const std::vector<char>& wall,
               const OpeningOptions& o, Parts* p) {
  std::vector<CellRect>& rects = p->rects;
  const std::vector<int>& host = p->host;
  std::vector<char>& sky = p->sky;
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t a = 0; a < rects.size() && !changed; ++a)
      for (size_t b = a + 1; b < rects.size() && !changed; ++b) {
        if (host[a] != host[b] || host[a] < 0 ||
            FaceBetween(r, rects[a], rects[b], o, sky[a] || sky[b]))
          continue;
        CellRect u{std::min(rects[a].iu0, rects[b].iu0), std::max(rects[a].iu1, rects[b].iu1),
                   std::min(rects[a].iv0, rects[b].iv0), std::max(rects[a].iv1, rects[b].iv1),
                   rects[a].support + rects[b].support};
        u = TrimWalled(r, wall, o, u);
        if (!FewWallPoints(r, u.iu0, u.iu1, u.iv0, u.iv1, o) ||
            CountSet(r, u, cand) < o.opening_min_seen_ratio * CellCount(u))
          continue;
        rects[a] = u;
        sky[a] = sky[a] || sky[b];
        p->Erase(b);
        changed = true;
      }
  }
}

// A blind doorway's cells fill this share of its rectangle ...
constexpr double kBlindMinFill = 0.6;
// ... and at most this share of them was seen through or shadowed, or has
// points within 1 m before or behind (an open leaf at its jamb, noise).
constexpr double kBlindMaxEvidence = 0.1;

}  // namespace

// Candidate rectangles: the seen-through parts of each gap (or, without any
// ray evidence on this wall, the gaps themselves: the size rules alone
// decide). Parts of one gap separated by frame bars or shadows are joined
// while their common rectangle stays nearly free of wall points.
std::vector<CellRect> Candidates(const WallRaster& r, const OpeningOptions& o) {
  const bool rays = HasRays(r);
  // Specks (fewer seen cells than the smallest opening's side) are noise, not parts.
  const int min_seen = static_cast<int>(std::ceil(o.window_min_width_m / r.cell));
  const SeenCells seen = SeenGapCells(r, rays, min_seen, o);
  Parts parts = PartsOf(r, seen, o);
  std::vector<char> wall(r.wall.size());
  for (size_t i = 0; i < wall.size(); ++i) wall[i] = r.wall[i] > 0;
  TrimParts(r, seen.cand, wall, min_seen, o, &parts);
  JoinParts(r, seen.cand, wall, o, &parts);
  std::vector<CellRect> out;
  for (const CellRect& c : parts.rects)
    if (CountSet(r, c, seen.cand) >= o.opening_min_seen_ratio * CellCount(c)) out.push_back(c);
  return out;
}

std::vector<CellRect> BlindDoorways(const WallRaster& r, const OpeningOptions& o) {
  std::vector<CellRect> out;
  if (!HasRays(r)) return out;  // Candidates takes every gap then
  std::vector<int> comp;
  std::vector<CellRect> rects;
  Components(r, r.gap, &comp, &rects);
  std::vector<int64_t> cells(rects.size(), 0), seen(rects.size(), 0), near(rects.size(), 0);
  for (size_t i = 0; i < comp.size(); ++i) {
    if (comp[i] < 0) continue;
    ++cells[comp[i]];
    seen[comp[i]] += r.through[i] > 0 || r.shadow[i] > 0;
    near[comp[i]] += r.near[i] > 0;
  }
  // The gap band's first and last rows (the floor and ceiling strips are no gap).
  const int v_lo = static_cast<int>(std::ceil(o.opening_border_m / r.cell));
  const int v_hi =
      static_cast<int>(std::floor((r.ceiling_z - r.floor_z - o.opening_border_m) / r.cell)) - 1;
  const double min_cells = o.door_min_width_m * o.door_min_height_m / (r.cell * r.cell);
  // A notch of the hole at a corner (a skirting's shadow, a jamb's foot)
  // widens its bounding rectangle: border strips mostly outside the hole are
  // trimmed off.
  auto in_hole = [&](int k, int u0, int u1, int v0, int v1) {
    int n = 0, in = 0;
    for (int iv = v0; iv <= v1; ++iv)
      for (int iu = u0; iu <= u1; ++iu) ++n, in += comp[r.Index(iu, iv)] == k;
    return in >= o.opening_enclosed_ratio * n;
  };
  for (size_t k = 0; k < rects.size(); ++k) {
    CellRect& c = rects[k];
    const int id = static_cast<int>(k);
    for (bool again = true; again && c.iu0 < c.iu1 && c.iv0 < c.iv1;) {
      again = false;
      if (!in_hole(id, c.iu0, c.iu0, c.iv0, c.iv1)) ++c.iu0, again = true;
      if (c.iu0 < c.iu1 && !in_hole(id, c.iu1, c.iu1, c.iv0, c.iv1)) --c.iu1, again = true;
      if (c.iv0 < c.iv1 && !in_hole(id, c.iu0, c.iu1, c.iv1, c.iv1)) --c.iv1, again = true;
    }
    // Enclosed by the wall but for the floor; its cells nearly all of the
    // rectangle (a hole, not a ragged notch) and nothing in or before them.
    if (c.iv0 > v_lo + 1 || c.iv1 >= v_hi || c.iu0 == 0 || c.iu1 == r.nu - 1) continue;
    const int64_t area = static_cast<int64_t>(c.iu1 - c.iu0 + 1) * (c.iv1 - c.iv0 + 1);
    if (cells[k] < min_cells || cells[k] < kBlindMinFill * area) continue;
    if (seen[k] > kBlindMaxEvidence * cells[k] || near[k] > kBlindMaxEvidence * cells[k]) continue;
    out.push_back(c);
  }
  return out;
}

}  // namespace scan2bim::stages::internal
