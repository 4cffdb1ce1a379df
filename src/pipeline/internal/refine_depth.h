// refine-openings' coarse search, second part: depth images on a wall plane
// (cells holding the mean depth behind / in front of the face) and the
// agreement of a dense cloud's image, shifted, with the TLS one.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "refine.h"
#include "refine_axes.h"
#include "scan2bim/pipeline/refine_openings.h"

namespace scan2bim::pipeline::internal {

// Depth-image cells: depths agree within kMatchM (kFaceTolM: internal/refine_axes.h).
constexpr double kMatchM = 0.025;

// A cell whose depths spread more than this is not scored (surfaces across
// the wall plane). A cell with nothing in it inside the opening (the hole:
// glass, or out of range) takes the depth `deep` that everything seen
// through the opening is clamped to: through an open door one sensor sees
// the next room where the other saw nothing, and both say "opening".
constexpr float kSteepM = 0.03f;

// Relief around an opening: reveals, sill boards and casings lie within this
// of its rectangle.
constexpr double kBandM = 0.15;

// The capture's wall face where the TLS sees the opening's inside (its hole or
// frame) contradicts the pose: a smaller window's capture otherwise scores
// well inside a bigger one's hole, whose reveals (steep cells) score nothing
// either way. Inside the opening's rectangle shrunk by kHoleMarginM (TLS
// opening edges are off by up to ~3 cm), a shift with more than
// kMaxIntrusionM2 of such face is not a candidate.
constexpr double kHoleMarginM = 0.03, kMaxIntrusionM2 = 0.03;

// A depth image on the wall plane: cell (i, j) = [s0 + i c, ...) x [z0 + j c, ...).
struct Grid {
  double s0 = 0, z0 = 0, cell = 0.04;
  int ns = 0, nz = 0;
  std::vector<float> sum, lo, hi;
  std::vector<int> cnt;
  Grid(double s0_, double z0_, double s1, double z1, double c)
      : s0(s0_),
        z0(z0_),
        cell(c),
        ns(static_cast<int>((s1 - s0_) / c) + 1),
        nz(static_cast<int>((z1 - z0_) / c) + 1),
        sum(static_cast<size_t>(ns) * nz, 0),
        lo(sum.size(), 1e9f),
        hi(sum.size(), -1e9f),
        cnt(sum.size(), 0) {}
  void Add(const Eigen::Vector3d& l) {
    const int i = static_cast<int>(std::floor((l.x() - s0) / cell));
    const int j = static_cast<int>(std::floor((l.y() - z0) / cell));
    if (i < 0 || j < 0 || i >= ns || j >= nz) return;
    const size_t k = static_cast<size_t>(j) * ns + i;
    const float q = static_cast<float>(l.z());
    sum[k] += q, lo[k] = std::min(lo[k], q), hi[k] = std::max(hi[k], q);
    ++cnt[k];
  }
  // The mean depth of a cell facing the wall normal: a cell whose depths
  // spread (a reveal, jamb or open leaf, seen differently from each
  // viewpoint) says nothing.
  bool At(int i, int j, float* q) const {
    if (i < 0 || j < 0 || i >= ns || j >= nz) return false;
    const size_t k = static_cast<size_t>(j) * ns + i;
    if (!cnt[k] || hi[k] - lo[k] > kSteepM) return false;
    *q = sum[k] / cnt[k];
    return true;
  }
  // TLS images: empty cells take the mean of their valid neighbours (the
  // TLS samples a wall 2 m away every 2 cm), then the empty cells inside the
  // opening (r shrunk by a cell) are its hole, at depth `deep`: any dense
  // surface there disagrees.
  void FillAndMarkHole(const Rect& r, double deep);
};

// Local depth kept in an image: in front up to front_m, everything deeper
// than the wall's far face (seen through the opening) at one depth.
bool ClampDepth(Eigen::Vector3d* l, double deep, const RefineOptions& o);

struct Cell {
  int i, j;
  float q, weight;
};

// The occupied cells of `pts` (local), weighted so that the wall face and the
// relief count half each (the relief locates the opening).
std::vector<Cell> Cells(const std::vector<Eigen::Vector3d>& pts, double s0, double z0, double cell,
                        double deep, size_t* relief);

// The TLS image cells [i0, i1) x [j0, j1) where relief belongs to the
// opening: its rectangle and kBandM around it.
struct Band {
  int i0, i1, j0, j1;
  Band(const Grid& g, const Rect& r)
      : i0(static_cast<int>(std::floor((r.s0 - kBandM - g.s0) / g.cell))),
        i1(static_cast<int>(std::ceil((r.s1 + kBandM - g.s0) / g.cell))),
        j0(static_cast<int>(std::floor((r.z0 - kBandM - g.z0) / g.cell))),
        j1(static_cast<int>(std::ceil((r.z1 + kBandM - g.z0) / g.cell))) {}
  bool In(int i, int j) const { return i >= i0 && i < i1 && j >= j0 && j < j1; }
};

// The TLS image cells whose centres lie inside the opening's rectangle
// shrunk by kHoleMarginM.
struct Inside {
  int i0, i1, j0, j1;
  Inside(const Grid& g, const Rect& r)
      : i0(static_cast<int>(std::ceil((r.s0 + kHoleMarginM - g.s0) / g.cell - 0.5))),
        i1(static_cast<int>(std::floor((r.s1 - kHoleMarginM - g.s0) / g.cell - 0.5)) + 1),
        j0(static_cast<int>(std::ceil((r.z0 + kHoleMarginM - g.z0) / g.cell - 0.5))),
        j1(static_cast<int>(std::floor((r.z1 - kHoleMarginM - g.z0) / g.cell - 0.5)) + 1) {}
  bool In(int i, int j) const { return i >= i0 && i < i1 && j >= j0 && j < j1; }
};

// Agreement of `cells` shifted by (di, dj) with `tls`: +weight where the
// depths agree (relief only within the opening's band: the relief that
// locates the cloud must be the opening's), -weight where they differ, over
// the total weight; -1 when the cloud's face intrudes into the opening (Inside).
double Score(const Grid& tls, const Band& band, const Inside& inside,
             const std::vector<Cell>& cells, int di, int dj);

}  // namespace scan2bim::pipeline::internal
