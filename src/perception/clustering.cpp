#include "perception/clustering.hpp"

#include "perception/internal/pcl_clustering.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

namespace apfsim::perception {

namespace {

// Squared distance exactly as FLANN's L2_Simple<float> computes it for PCL's
// KdTreeFLANN (accumulate dx^2, dy^2, dz^2 in float, in that order). This
// file is compiled with -ffp-contract=off so no FMA changes the rounding.
inline float dist2_flann(const float* a, const float* b) {
  float d = 0.0f;
  const float dx = a[0] - b[0];
  d += dx * dx;
  const float dy = a[1] - b[1];
  d += dy * dy;
  const float dz = a[2] - b[2];
  d += dz * dz;
  return d;
}

// p.allFinite() without its reduction's early exits: three compares.
inline bool finite3(const Eigen::Vector3f& p) {
  // int operands: a bitwise and of three flags, no short circuit (clang's
  // -Wbitwise-instead-of-logical asks for the casts).
  return (static_cast<int>(std::isfinite(p.x())) & static_cast<int>(std::isfinite(p.y())) &
          static_cast<int>(std::isfinite(p.z()))) != 0;
}

// LSD radix sort of (key, value) pairs on the low `bits` bits of key; stable.
// The histograms of every digit come from one read of the keys. Points of a
// scan come in runs of one cell, so the histograms and the first pass keep
// the current bucket's count in a register while its digit repeats: an
// increment in memory per key would wait on the one before it for every key
// of a run.
void radix_sort(std::vector<std::uint64_t>* keys, std::vector<int>* values, int bits) {
  constexpr int kDigit = 11;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << kDigit) - 1;
  const size_t n = keys->size();
  if (n == 0 || bits <= 0) return;
  const int passes = (bits + kDigit - 1) / kDigit;
  std::vector<std::uint32_t> count(static_cast<size_t>(passes) << kDigit, 0);
  for (int d = 0; d < passes; ++d) {
    std::uint32_t* c = &count[static_cast<size_t>(d) << kDigit];
    const int shift = d * kDigit;
    std::uint64_t run_digit = ((*keys)[0] >> shift) & kMask;
    std::uint32_t run = 0;
    for (size_t i = 0; i < n; ++i) {
      const std::uint64_t digit = ((*keys)[i] >> shift) & kMask;
      if (digit != run_digit) {
        c[run_digit] += run;
        run_digit = digit;
        run = 0;
      }
      ++run;
    }
    c[run_digit] += run;
  }
  std::vector<std::uint64_t> k2(n);
  std::vector<int> v2(n);
  for (int d = 0; d < passes; ++d) {
    std::uint32_t* c = &count[static_cast<size_t>(d) << kDigit];
    std::uint32_t sum = 0;
    for (size_t b = 0; b <= kMask; ++b) {
      const std::uint32_t t = c[b];
      c[b] = sum;
      sum += t;
    }
    const int shift = d * kDigit;
    const std::uint64_t* k = keys->data();
    const int* v = values->data();
    if (d == 0) {
      // Input order: runs of one cell.
      std::uint64_t run_digit = (k[0] >> shift) & kMask;
      std::uint32_t at = c[run_digit];
      for (size_t i = 0; i < n; ++i) {
        const std::uint64_t digit = (k[i] >> shift) & kMask;
        if (digit != run_digit) {
          c[run_digit] = at;
          run_digit = digit;
          at = c[digit];
        }
        k2[at] = k[i];
        v2[at] = v[i];
        ++at;
      }
    } else {
      // Sorted by the lower digits, these digits change at almost every key:
      // a branch on them would be mispredicted about as often.
      for (size_t i = 0; i < n; ++i) {
        const std::uint32_t at = c[(k[i] >> shift) & kMask]++;
        k2[at] = k[i];
        v2[at] = v[i];
      }
    }
    keys->swap(k2);
    values->swap(v2);
  }
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<size_t>(x)] != x) {
      const int p = parent[static_cast<size_t>(x)];
      parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(p)];  // path halving
      x = parent[static_cast<size_t>(x)];
    }
    return x;
  }
  void unite_roots(int ra, int rb) {
    if (ra < rb) std::swap(ra, rb);
    parent[static_cast<size_t>(ra)] = rb;
  }
};

// Groups point indices into clusters by component label, dropping components
// outside [min_points, max_points]; clusters ordered by smallest index.
template <typename LabelOf>
std::vector<std::vector<int>> collect(size_t n, size_t labels, LabelOf label_of, size_t min_points,
                                      size_t max_points) {
  std::vector<size_t> size(labels, 0);
  for (size_t i = 0; i < n; ++i) ++size[static_cast<size_t>(label_of(i))];
  std::vector<int> cluster_of(labels, -1);
  std::vector<std::vector<int>> out;
  for (size_t i = 0; i < n; ++i) {
    const size_t l = static_cast<size_t>(label_of(i));
    if (size[l] < min_points || size[l] > max_points) continue;
    if (cluster_of[l] < 0) {
      cluster_of[l] = static_cast<int>(out.size());
      out.emplace_back();
      out.back().reserve(size[l]);
    }
    out[static_cast<size_t>(cluster_of[l])].push_back(static_cast<int>(i));
  }
  return out;
}

// Cell coordinates c = floor(p * inv_cell) (grid anchored at the world
// origin), shifted by their minimum and by `pad`, packed into one key
// x + X (y + Y z) (X, Y, Z include `pad` empty cells on both sides); then
// (key, point index) radix-sorted. False if the grid needs more than 62 bits.
bool cell_keys(const std::vector<Eigen::Vector3f>& points, double inv_cell, int pad, std::vector<std::uint64_t>* keys,
               std::vector<int>* order, std::array<std::uint64_t, 3>* dims_out = nullptr) {
  const size_t n = points.size();
  // Cells per axis (|c| < 1e9 fits 32 bits), then their bounds.
  std::array<std::vector<std::int32_t>, 3> cell;
  for (auto& c : cell) c.resize(n);
  std::array<std::int32_t, 3> lo32, hi32;
  lo32.fill(std::numeric_limits<std::int32_t>::max());
  hi32.fill(std::numeric_limits<std::int32_t>::min());
  for (size_t i = 0; i < n; ++i) {
    for (size_t k = 0; k < 3; ++k) {
      const double x = static_cast<double>(points[i][static_cast<int>(k)]) * inv_cell;
      // floor(x) in (-1e9, 1e9), or give up: bounded so that the rounding of
      // p * inv_cell stays below 1e-7 cells.
      if (!(x >= -999999999.0 && x < 1.0e9)) return false;
      // floor by truncation, one down for negative non-integers (exact here;
      // no branch: the sign of a scan's coordinates is anyone's guess).
      const std::int32_t c = static_cast<std::int32_t>(x);
      const std::int32_t f = c - static_cast<std::int32_t>(static_cast<double>(c) > x);
      cell[k][i] = f;
      lo32[k] = std::min(lo32[k], f);
      hi32[k] = std::max(hi32[k], f);
    }
  }
  std::array<std::int64_t, 3> lo{}, hi{};
  for (size_t k = 0; k < 3; ++k) {
    lo[k] = n == 0 ? 0 : lo32[k];
    hi[k] = n == 0 ? 0 : hi32[k];
  }
  std::array<std::uint64_t, 3> dims{};
  double total = 1.0;
  for (size_t k = 0; k < 3; ++k) {
    const double span = static_cast<double>(hi[k] - lo[k]) + 1.0 + 2.0 * pad;
    if (!(span < 4.0e9)) return false;
    dims[k] = static_cast<std::uint64_t>(span);
    total *= span;
  }
  if (!(total < 4.0e18)) return false;
  int bits = 1;
  while (bits < 63 && static_cast<double>(std::uint64_t{1} << bits) < total) ++bits;
  const std::uint64_t X = dims[0], XY = dims[0] * dims[1];
  keys->resize(n);
  order->resize(n);
  for (size_t i = 0; i < n; ++i) {
    std::array<std::uint64_t, 3> c{};
    for (size_t k = 0; k < 3; ++k) c[k] = static_cast<std::uint64_t>(cell[k][i] - lo[k] + pad);
    (*keys)[i] = c[0] + X * c[1] + XY * c[2];
    (*order)[i] = static_cast<int>(i);
  }
  radix_sort(keys, order, bits);
  if (dims_out) *dims_out = dims;
  return true;
}

// The occupied cells of the fast back end: cell c holds the sorted points
// [start[c], start[c + 1]), copied into pts (x y z per point, float, m).
struct CellGrid {
  std::vector<std::uint64_t> cell_key;  // packed key of every cell, increasing
  std::vector<int> start;               // cells + 1 entries
  std::vector<float> pts;               // 3 per point, in sorted order [m]
  std::vector<int> cell_of_point;       // per input point
  std::vector<float> box;               // 6 per cell: AABB lo xyz, hi xyz [m]
};

// Splits the sorted (key, point) pairs into cells and copies the points in that order.
void group_cells(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint64_t>& keys,
                 const std::vector<int>& order, CellGrid* g) {
  const size_t n = points.size();
  g->pts.resize(3 * n);
  g->cell_of_point.resize(n);
  for (size_t k = 0; k < n; ++k) {
    if (k == 0 || keys[k] != keys[k - 1]) {
      g->cell_key.push_back(keys[k]);
      g->start.push_back(static_cast<int>(k));
    }
    const auto& p = points[static_cast<size_t>(order[k])];
    g->pts[3 * k] = p.x();
    g->pts[3 * k + 1] = p.y();
    g->pts[3 * k + 2] = p.z();
    g->cell_of_point[static_cast<size_t>(order[k])] = static_cast<int>(g->cell_key.size() - 1);
  }
  g->start.push_back(static_cast<int>(n));
}

// Axis-aligned bounding box of the points of every cell [m].
void cell_boxes(CellGrid* g) {
  const size_t cells = g->cell_key.size();
  const std::vector<int>& start = g->start;
  const std::vector<float>& pts = g->pts;
  g->box.resize(6 * cells);  // lo xyz, hi xyz
  for (size_t c = 0; c < cells; ++c) {
    float* b = &g->box[6 * c];
    for (int a = 0; a < 3; ++a) {
      b[a] = std::numeric_limits<float>::infinity();
      b[3 + a] = -std::numeric_limits<float>::infinity();
    }
    for (int k = start[c]; k < start[c + 1]; ++k) {
      for (int a = 0; a < 3; ++a) {
        const float v = pts[3 * static_cast<size_t>(k) + static_cast<size_t>(a)];
        b[a] = std::min(b[a], v);
        b[3 + a] = std::max(b[3 + a], v);
      }
    }
  }
}

// Joins two cells of the grid if any of their point pairs passes PCL's test
// (squared distance < r2, float): by the AABBs alone where they decide it.
struct CellJoiner {
  const CellGrid& g;
  UnionFind& uf;
  float r2;     // squared tolerance [m^2]
  double far2;  // AABB gap^2 above this: surely apart [m^2]
  double near2; // AABB span^2 below this: surely within tol [m^2]

  // *ra: the root of a, kept by the caller across a's neighbours (a union
  // makes the smaller index the root, so the partition and every root are
  // those of finding a afresh each time).
  void operator()(size_t a, size_t b, int* ra_io) const {
    const int ra = *ra_io;
    const int rb = uf.find(static_cast<int>(b));
    if (ra == rb) return;
    const float* ba = &g.box[6 * a];
    const float* bb = &g.box[6 * b];
    double gap2 = 0.0, span2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double gk = std::max({0.0, static_cast<double>(bb[k]) - ba[3 + k], static_cast<double>(ba[k]) - bb[3 + k]});
      const double sk = std::max(static_cast<double>(bb[3 + k]) - ba[k], static_cast<double>(ba[3 + k]) - bb[k]);
      gap2 += gk * gk;
      span2 += sk * sk;
    }
    if (gap2 > far2) return;
    if (span2 < near2) {
      uf.unite_roots(ra, rb);
      *ra_io = std::min(ra, rb);
      return;
    }
    for (int i = g.start[a]; i < g.start[a + 1]; ++i) {
      const float* pi = &g.pts[3 * static_cast<size_t>(i)];
      // A point surely farther than tol from b's box is farther from all of b's points.
      double pg2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double gk = std::max({0.0, static_cast<double>(bb[k]) - pi[k], static_cast<double>(pi[k]) - bb[3 + k]});
        pg2 += gk * gk;
      }
      if (pg2 > far2) continue;
      for (int j = g.start[b]; j < g.start[b + 1]; ++j) {
        if (dist2_flann(pi, &g.pts[3 * static_cast<size_t>(j)]) < r2) {
          uf.unite_roots(ra, rb);
          *ra_io = std::min(ra, rb);
          return;
        }
      }
    }
  }
};

// Key offsets of the 12 half-space neighbour rows (dy, dz) with dz > 0, or
// dz == 0 and dy > 0, for a grid of row length X and layer size XY cells.
std::vector<std::uint64_t> neighbour_row_offsets(std::uint64_t X, std::uint64_t XY) {
  std::vector<std::uint64_t> row_offset;
  for (int dz = 0; dz <= 2; ++dz) {
    for (int dy = -2; dy <= 2; ++dy) {
      if (dz == 0 && dy <= 0) continue;
      // Unsigned wrap-around is intended: keys stay in range thanks to the padding.
      row_offset.push_back(static_cast<std::uint64_t>(dz) * XY + static_cast<std::uint64_t>(static_cast<std::int64_t>(dy)) * X);
    }
  }
  return row_offset;
}

// Visits every cell in key order and tries to join it with its neighbours
// after it: the next 2 keys of its row and 5 keys of each neighbour row.
void join_neighbour_cells(const CellGrid& g, const std::vector<std::uint64_t>& row_offset, const CellJoiner& try_join) {
  const std::vector<std::uint64_t>& cell_key = g.cell_key;
  const size_t cells = cell_key.size();
  std::vector<size_t> row_ptr(row_offset.size(), 0);
  for (size_t c = 0; c < cells; ++c) {
    const std::uint64_t key = cell_key[c];
    int root = try_join.uf.find(static_cast<int>(c));
    for (size_t q = c + 1; q < cells && cell_key[q] <= key + 2; ++q) try_join(c, q, &root);
    for (size_t r = 0; r < row_offset.size(); ++r) {
      const std::uint64_t first = key + row_offset[r] - 2;
      size_t& p = row_ptr[r];
      while (p < cells && cell_key[p] < first) ++p;
      for (size_t q = p; q < cells && cell_key[q] <= first + 4; ++q) try_join(c, q, &root);
    }
  }
}

// The fast back end. Cells have edge s = tol / sqrt(3) * (1 - 1e-4), so any
// two points of one cell are closer than tol (always neighbours, with a wide
// margin over float rounding) and a neighbour can be at most 2 cells away per
// axis. Points are sorted by cell key (radix sort); cells are the nodes of a
// union-find. Neighbouring cells in the half-space "after" a cell lie in 12
// rows of 5 consecutive keys plus the next 2 keys of the cell's own row; each
// row is found with a pointer that only moves forward while the cells are
// visited in key order (no hashing, no binary search). A cell pair is joined
// without looking at points if the AABBs are surely within tol, skipped if
// surely apart, otherwise on the first point pair passing PCL's exact test.
// Returns false (caller falls back to PCL) if |p| / cell exceeds 1e9 or the
// grid does not fit 62 bits.
bool fast_clusters(const std::vector<Eigen::Vector3f>& points, float tol_f, size_t min_points, size_t max_points,
                   std::vector<std::vector<int>>* out) {
  const size_t n = points.size();
  const float r2 = static_cast<float>(static_cast<double>(tol_f) * static_cast<double>(tol_f));
  if (!(r2 > 0.0f)) {
    // PCL finds no neighbour at all (not even the query point itself).
    *out = collect(n, n, [](size_t i) { return i; }, min_points, max_points);
    return true;
  }
  const double r2d = static_cast<double>(r2);
  const double cell = static_cast<double>(tol_f) / std::sqrt(3.0) * (1.0 - 1e-4);
  const double inv = 1.0 / cell;

  std::vector<std::uint64_t> keys;
  std::vector<int> order;
  std::array<std::uint64_t, 3> dims{};
  if (!cell_keys(points, inv, 2, &keys, &order, &dims)) return false;
  const std::uint64_t X = dims[0];
  const std::uint64_t XY = dims[0] * dims[1];

  CellGrid grid;
  group_cells(points, keys, order, &grid);
  cell_boxes(&grid);

  UnionFind uf(grid.cell_key.size());
  const double far2 = r2d * (1.0 + 1e-5);
  const double near2 = r2d * (1.0 - 1e-5);
  const CellJoiner try_join{grid, uf, r2, far2, near2};
  join_neighbour_cells(grid, neighbour_row_offsets(X, XY), try_join);

  const size_t cells = grid.cell_key.size();
  std::vector<int> root(cells);
  for (size_t c = 0; c < cells; ++c) root[c] = uf.find(static_cast<int>(c));
  *out = collect(n, cells, [&](size_t i) { return root[static_cast<size_t>(grid.cell_of_point[i])]; }, min_points,
                 max_points);
  return true;
}

}  // namespace

std::vector<Eigen::Vector3f> preprocess(const std::vector<Eigen::Vector3f>& points_W, const ClusteringConfig& config) {
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(points_W.size());
  const float zmin = static_cast<float>(config.ground_height_m);
  for (const auto& p : points_W) {
    if (!finite3(p)) continue;
    if (config.ground_removal && p.z() < zmin) continue;
    kept.push_back(p);
  }
  if (!(config.voxel_m > 0.0) || !std::isfinite(config.voxel_m) || kept.empty()) return kept;

  // Voxel filter: cell = floor(p / voxel_m); centroid per cell; cells in order
  // of their first point. Cells are grouped by a radix sort of packed keys
  // (stable, so each cell's points stay in input order).
  const double inv = 1.0 / config.voxel_m;
  std::vector<std::uint64_t> keys;
  std::vector<int> order;
  if (!cell_keys(kept, inv, 0, &keys, &order)) {
    // Extent / voxel ratio beyond 2^62 cells: fall back to sorting coordinates.
    std::vector<std::array<double, 3>> cell(kept.size());
    for (size_t i = 0; i < kept.size(); ++i) {
      for (int k = 0; k < 3; ++k) cell[i][static_cast<size_t>(k)] = std::floor(static_cast<double>(kept[i][k]) * inv);
    }
    order.resize(kept.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cell[static_cast<size_t>(a)] < cell[static_cast<size_t>(b)]; });
    keys.resize(kept.size());
    std::uint64_t id = 0;
    for (size_t k = 0; k < order.size(); ++k) {
      if (k > 0 && cell[static_cast<size_t>(order[k])] != cell[static_cast<size_t>(order[k - 1])]) ++id;
      keys[k] = id;
    }
  }
  std::vector<std::pair<int, Eigen::Vector3f>> voxels;  // (first index, centroid)
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (j < order.size() && keys[j] == keys[i]) {
      sum += kept[static_cast<size_t>(order[j])].cast<double>();
      ++j;
    }
    voxels.emplace_back(order[i], (sum / static_cast<double>(j - i)).cast<float>());
    i = j;
  }
  std::sort(voxels.begin(), voxels.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector3f> out;
  out.reserve(voxels.size());
  for (const auto& v : voxels) out.push_back(v.second);
  return out;
}

bool backend_available(ClusteringBackend backend, std::string* error) {
  return backend != ClusteringBackend::kPcl || internal::pcl_module(error) != nullptr;
}

std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector3f>& points, double tolerance_m,
                                                 int min_points, int max_points, ClusteringBackend backend) {
  const float tol_f = static_cast<float>(tolerance_m);
  if (!(tol_f > 0.0f) || !std::isfinite(tol_f) || points.empty() || max_points < 0) return {};
  const auto min_p = static_cast<unsigned>(std::max(0, min_points));
  const auto max_p = static_cast<unsigned>(max_points);
  for (const auto& p : points) {
    if (!finite3(p)) return {};  // precondition violated (preprocess removes these)
  }
  if (backend == ClusteringBackend::kFast) {
    std::vector<std::vector<int>> out;
    if (fast_clusters(points, tol_f, min_p, max_p, &out)) return out;
    // Grid too large for 62-bit keys (absurd extent / tolerance ratio).
  }
  return internal::pcl_euclidean_clusters(points, tol_f, min_p, max_p);
}

PerceivedObstacle summarize(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                            const Vec3& sensor_W_m) {
  PerceivedObstacle o;
  o.points = static_cast<int>(indices.size());
  if (indices.empty()) return o;
  Vec3 sum = Vec3::Zero();
  o.min_W_m = Vec3::Constant(std::numeric_limits<double>::infinity());
  o.max_W_m = -o.min_W_m;
  double best = std::numeric_limits<double>::infinity();
  for (int i : indices) {
    const Vec3 p = points[static_cast<size_t>(i)].cast<double>();
    sum += p;
    o.min_W_m = o.min_W_m.cwiseMin(p);
    o.max_W_m = o.max_W_m.cwiseMax(p);
    const double d2 = (p - sensor_W_m).squaredNorm();
    if (d2 < best) {
      best = d2;
      o.nearest_W_m = p;
    }
  }
  o.centroid_W_m = sum / static_cast<double>(indices.size());
  return o;
}

std::vector<PerceivedObstacle> cluster(const std::vector<Eigen::Vector3f>& points_W, const Vec3& sensor_W_m,
                                       const ClusteringConfig& config, ClusteringBackend backend) {
  const std::vector<Eigen::Vector3f> pts = preprocess(points_W, config);
  const auto clusters = euclidean_clusters(pts, config.tolerance_m, config.min_points, config.max_points, backend);
  std::vector<PerceivedObstacle> out;
  out.reserve(clusters.size());
  for (const auto& c : clusters) out.push_back(summarize(pts, c, sensor_W_m));
  return out;
}

}  // namespace apfsim::perception
