#include "perception/clustering.hpp"

#include "perception/internal/pcl_clustering.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if APFSIM_HAS_SIMD_LEVELS
#include <immintrin.h>
#endif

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

// The connected components of the neighbour relation: a label per point
// and the size of every label.
struct Components {
  std::vector<int> label;    // per point
  std::vector<size_t> size;  // per label
};

// The cluster of every label, -1 for components outside [min_points,
// max_points]; clusters numbered in order of their smallest point index.
std::vector<int> cluster_of_label(const Components& c, size_t min_points, size_t max_points, size_t* clusters) {
  std::vector<int> cluster_of(c.size.size(), -1);
  std::vector<char> kept(c.size.size());
  for (size_t l = 0; l < c.size.size(); ++l) kept[l] = c.size[l] >= min_points && c.size[l] <= max_points;
  int next = 0;
  for (int l : c.label) {
    if (kept[static_cast<size_t>(l)] && cluster_of[static_cast<size_t>(l)] < 0) cluster_of[static_cast<size_t>(l)] = next++;
  }
  *clusters = static_cast<size_t>(next);
  return cluster_of;
}

// Point indices of every cluster, increasing; clusters ordered by smallest index.
std::vector<std::vector<int>> collect(const Components& c, size_t min_points, size_t max_points) {
  size_t clusters = 0;
  const std::vector<int> cluster_of = cluster_of_label(c, min_points, max_points, &clusters);
  std::vector<std::vector<int>> out(clusters);
  for (size_t l = 0; l < cluster_of.size(); ++l) {
    if (cluster_of[l] >= 0) out[static_cast<size_t>(cluster_of[l])].reserve(c.size[l]);
  }
  for (size_t i = 0; i < c.label.size(); ++i) {
    const int k = cluster_of[static_cast<size_t>(c.label[i])];
    if (k >= 0) out[static_cast<size_t>(k)].push_back(static_cast<int>(i));
  }
  return out;
}

// floor(x) for x in (-1e9, 1e9): truncation, one down for negative
// non-integers (exact here; no branch: the sign of a scan's coordinates is
// anyone's guess).
inline std::int32_t floor_i32(double x) {
  const std::int32_t c = static_cast<std::int32_t>(x);
  return c - static_cast<std::int32_t>(static_cast<double>(c) > x);
}

// The points as one array x y z x y z ... (nullptr if there are none).
static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f is three packed floats");
const float* flat(const std::vector<Eigen::Vector3f>& points) { return points.empty() ? nullptr : points[0].data(); }

#if defined(__SSE2__)
// floor_i32(x * inv) of four floats, by its operations (truncate to int32,
// back to double, one down where that is above).
inline __m128i floor4(__m128 xf, __m128d vinv) {
  const __m128d dl = _mm_mul_pd(_mm_cvtps_pd(xf), vinv);
  const __m128d dh = _mm_mul_pd(_mm_cvtps_pd(_mm_movehl_ps(xf, xf)), vinv);
  const __m128i tl = _mm_cvttpd_epi32(dl);
  const __m128i th = _mm_cvttpd_epi32(dh);
  const __m128d down_l = _mm_cmpgt_pd(_mm_cvtepi32_pd(tl), dl);  // all ones: -1 as int32
  const __m128d down_h = _mm_cmpgt_pd(_mm_cvtepi32_pd(th), dh);
  const __m128i t = _mm_unpacklo_epi64(tl, th);
  const __m128i down =
      _mm_castps_si128(_mm_shuffle_ps(_mm_castpd_ps(down_l), _mm_castpd_ps(down_h), _MM_SHUFFLE(2, 0, 2, 0)));
  return _mm_add_epi32(t, down);
}
#endif

// The float min and max of the coordinates x[j] in 12 lanes (lane j % 12,
// so lane l holds axis l % 3) and out[j] = floor_i32(x[j] * inv) for j < m,
// in one pass; with SSE2, 12 at a time. A value with |x[j] * inv| >= 1e9
// gets an unspecified cell (the caller rejects such bounds).
void floors_and_bounds(const float* __restrict x, size_t m, double inv, std::int32_t* __restrict out,
                       std::array<float, 12>* lo_l, std::array<float, 12>* hi_l) {
  lo_l->fill(std::numeric_limits<float>::infinity());
  hi_l->fill(-std::numeric_limits<float>::infinity());
  size_t j = 0;
#if defined(__SSE2__)
  const __m128d vinv = _mm_set1_pd(inv);
  __m128 mn[3], mx[3];
  for (int q = 0; q < 3; ++q) {
    mn[q] = _mm_set1_ps(std::numeric_limits<float>::infinity());
    mx[q] = _mm_set1_ps(-std::numeric_limits<float>::infinity());
  }
  for (; j + 12 <= m; j += 12) {
    for (int q = 0; q < 3; ++q) {
      const __m128 v = _mm_loadu_ps(x + j + 4 * q);
      mn[q] = _mm_min_ps(mn[q], v);
      mx[q] = _mm_max_ps(mx[q], v);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + j + 4 * q), floor4(v, vinv));
    }
  }
  for (int q = 0; q < 3; ++q) {
    _mm_storeu_ps(lo_l->data() + 4 * q, mn[q]);
    _mm_storeu_ps(hi_l->data() + 4 * q, mx[q]);
  }
#endif
  for (; j < m; ++j) {
    const size_t l = j % 12;
    (*lo_l)[l] = std::min((*lo_l)[l], x[j]);
    (*hi_l)[l] = std::max((*hi_l)[l], x[j]);
    const double v = static_cast<double>(x[j]) * inv;
    out[j] = v > -1.0e9 && v < 1.0e9 ? floor_i32(v) : 0;
  }
}

// Cell ids by packed cell key, in order of first appearance: open
// addressing with linear probing, at most half full.
class CellIdMap {
 public:
  explicit CellIdMap(size_t points) {
    size_t slots = 64;
    while (slots < points / 4) slots <<= 1;
    reset(slots);
  }
  // The id of the cell with this key; a new cell gets the next id.
  std::uint32_t id(std::uint64_t key) {
    size_t s = slot(key);
    for (; keys_[s] != kEmpty; s = (s + 1) & mask_) {
      if (keys_[s] == key) return ids_[s];
    }
    const auto id = static_cast<std::uint32_t>(key_of_id_.size());
    keys_[s] = key;
    ids_[s] = id;
    key_of_id_.push_back(key);
    if (2 * key_of_id_.size() > keys_.size()) grow();
    return id;
  }
  const std::vector<std::uint64_t>& key_of_id() const { return key_of_id_; }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // keys fit 62 bits
  size_t slot(std::uint64_t key) const { return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_); }
  void reset(size_t slots) {
    keys_.assign(slots, kEmpty);
    ids_.assign(slots, 0);
    mask_ = slots - 1;
    shift_ = 64;
    for (size_t s = slots; s > 1; s >>= 1) --shift_;
  }
  void grow() {
    reset(2 * keys_.size());
    for (size_t id = 0; id < key_of_id_.size(); ++id) {
      size_t s = slot(key_of_id_[id]);
      while (keys_[s] != kEmpty) s = (s + 1) & mask_;
      keys_[s] = key_of_id_[id];
      ids_[s] = static_cast<std::uint32_t>(id);
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> ids_;
  std::vector<std::uint64_t> key_of_id_;
  size_t mask_ = 0;
  int shift_ = 64;
};

// n elements of T left uninitialized, for arrays whose every element is
// written before it is read: a vector's resize would zero-fill them first
// (about 300 KB a scan). resize() keeps no contents.
template <class T>
class Scratch {
 public:
  void resize(size_t n) {
    if (n > capacity_) {
      data_.reset(new T[n]);  // default-initialized: no fill for arithmetic T
      capacity_ = n;
    }
    size_ = n;
  }
  size_t size() const { return size_; }
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }

 private:
  std::unique_ptr<T[]> data_;
  size_t size_ = 0, capacity_ = 0;
};

// The occupied cells of a grid: cell c holds the points [start[c],
// start[c + 1]) of pts, in input order, and cells are in increasing key
// order.
struct CellGrid {
  std::vector<std::uint64_t> cell_key;  // packed key of every cell, increasing
  std::vector<int> start;               // cells + 1 entries
  Scratch<float> pts;                   // 3 per point, in cell order [m]
  Scratch<int> point_index;             // input index of every point of pts
  Scratch<int> cell_of_point;           // per input point
  std::array<std::uint64_t, 3> dims{};  // cells per axis, padding included
};

// The bounds of the cells floor(p * inv_cell) in *lo, *hi from the lanes
// of floors_and_bounds; false if a coordinate / cell is outside (-1e9,
// 1e9). p * inv_cell is monotone in p, so the bounds' cells are the cells'
// bounds.
bool cell_bounds(const std::array<float, 12>& lo_l, const std::array<float, 12>& hi_l, double inv_cell,
                 std::array<std::int64_t, 3>* lo, std::array<std::int64_t, 3>* hi) {
  for (size_t k = 0; k < 3; ++k) {
    float lo_f = lo_l[k], hi_f = hi_l[k];
    for (size_t l = k + 3; l < 12; l += 3) {
      lo_f = std::min(lo_f, lo_l[l]);
      hi_f = std::max(hi_f, hi_l[l]);
    }
    const double x_lo = static_cast<double>(lo_f) * inv_cell;
    const double x_hi = static_cast<double>(hi_f) * inv_cell;
    // Bounded so that the rounding of p * inv_cell stays below 1e-7 cells.
    if (!(x_lo >= -999999999.0 && x_hi < 1.0e9)) return false;
    (*lo)[k] = floor_i32(x_lo);
    (*hi)[k] = floor_i32(x_hi);
  }
  return true;
}

// The cell ids 0..keys.size()-1 in increasing order of their keys
// (distinct): an LSD radix sort, one pass per byte the largest key has.
std::vector<std::uint32_t> ids_by_key(const std::vector<std::uint64_t>& keys) {
  const size_t cells = keys.size();
  std::vector<std::uint32_t> order(cells), other(cells);
  std::iota(order.begin(), order.end(), 0u);
  const std::uint64_t largest = keys.empty() ? 0 : *std::max_element(keys.begin(), keys.end());
  for (int shift = 0; shift < 64 && (shift == 0 || (largest >> shift) != 0); shift += 8) {
    std::array<std::uint32_t, 257> at{};
    for (std::uint32_t id : order) ++at[((keys[id] >> shift) & 0xFF) + 1];
    for (size_t b = 1; b < at.size(); ++b) at[b] += at[b - 1];
    for (std::uint32_t id : order) other[at[(keys[id] >> shift) & 0xFF]++] = id;
    order.swap(other);
  }
  return order;
}

// The grid of cells floor(p * inv_cell) (anchored at the world origin),
// shifted by their minimum and by `pad`, keyed x + X (y + Y z) (X, Y, Z
// include `pad` empty cells on both sides). The cells and the bounds come
// from one pass over the coordinates; each point's cell id from a hash of
// its key (consecutive points of a scan often share one); the cells are then
// radix-sorted by key and the points counted into them in input order.
// False if a coordinate / cell exceeds 1e9 or the grid needs more than 62
// bits. Points must be finite.
bool build_grid(const std::vector<Eigen::Vector3f>& points, double inv_cell, int pad, CellGrid* g) {
  const size_t n = points.size();
  Scratch<std::int32_t> f;  // every point's cell, x y z
  f.resize(3 * n);
  std::array<float, 12> lo_l, hi_l;
  floors_and_bounds(flat(points), 3 * n, inv_cell, f.data(), &lo_l, &hi_l);
  std::array<std::int64_t, 3> lo{}, hi{};
  if (n > 0 && !cell_bounds(lo_l, hi_l, inv_cell, &lo, &hi)) return false;
  double total = 1.0;
  for (size_t k = 0; k < 3; ++k) {
    const double span = static_cast<double>(hi[k] - lo[k]) + 1.0 + 2.0 * pad;
    if (!(span < 4.0e9)) return false;
    g->dims[k] = static_cast<std::uint64_t>(span);
    total *= span;
  }
  if (!(total < 4.0e18)) return false;
  const std::uint64_t X = g->dims[0], XY = g->dims[0] * g->dims[1];

  // The cell id of every point. A small direct-mapped cache of keys sits in
  // front of the map: the rings of one column fall in a few cells, which the
  // next columns hit again.
  CellIdMap map(n);
  Scratch<std::uint32_t> id_of_point;
  id_of_point.resize(n);
  std::vector<int> count;  // points per cell id
  constexpr size_t kCache = 64;
  std::array<std::uint64_t, kCache> cache_key;
  std::array<std::uint32_t, kCache> cache_id{};
  cache_key.fill(~std::uint64_t{0});
  for (size_t i = 0; i < n; ++i) {
    std::array<std::uint64_t, 3> c{};
    for (size_t k = 0; k < 3; ++k) c[k] = static_cast<std::uint64_t>(f[3 * i + k] - lo[k] + pad);
    const std::uint64_t key = c[0] + X * c[1] + XY * c[2];
    const size_t s = static_cast<size_t>(key ^ (key >> 6) ^ (key >> 12)) & (kCache - 1);
    if (cache_key[s] != key) {
      cache_key[s] = key;
      cache_id[s] = map.id(key);
      if (cache_id[s] == count.size()) count.push_back(0);
    }
    id_of_point[i] = cache_id[s];
    ++count[cache_id[s]];
  }
  const std::vector<std::uint64_t>& key_of_id = map.key_of_id();
  const size_t cells = key_of_id.size();

  // Cells in key order: rank_of_id.
  const std::vector<std::uint32_t> by_key = ids_by_key(key_of_id);
  std::vector<std::uint32_t> rank_of_id(cells);
  g->cell_key.resize(cells);
  g->start.resize(cells + 1);
  int at = 0;
  for (size_t r = 0; r < cells; ++r) {
    const std::uint32_t id = by_key[r];
    rank_of_id[id] = static_cast<std::uint32_t>(r);
    g->cell_key[r] = key_of_id[id];
    g->start[r] = at;
    at += count[id];
  }
  g->start[cells] = at;

  // Every point to the next free place of its cell, in input order.
  std::vector<int> next(g->start.begin(), g->start.end() - 1);
  g->pts.resize(3 * n);
  g->point_index.resize(n);
  g->cell_of_point.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const std::uint32_t r = rank_of_id[id_of_point[i]];
    const auto k = static_cast<size_t>(next[r]++);
    g->pts[3 * k] = points[i].x();
    g->pts[3 * k + 1] = points[i].y();
    g->pts[3 * k + 2] = points[i].z();
    g->point_index[k] = static_cast<int>(i);
    g->cell_of_point[i] = static_cast<int>(r);
  }
  return true;
}

// Axis-aligned bounding boxes of the grid's cells [m], each made the first
// time it is asked for (most cell pairs are joined before their boxes are
// needed).
class CellBoxes {
 public:
  explicit CellBoxes(const CellGrid& g) : g_(g), box_(6 * g.cell_key.size()), made_(g.cell_key.size(), 0) {}
  // lo xyz, hi xyz of cell c.
  const float* of(size_t c) {
    float* b = &box_[6 * c];
    if (made_[c]) return b;
    for (int a = 0; a < 3; ++a) {
      b[a] = std::numeric_limits<float>::infinity();
      b[3 + a] = -std::numeric_limits<float>::infinity();
    }
    for (int k = g_.start[c]; k < g_.start[c + 1]; ++k) {
      for (int a = 0; a < 3; ++a) {
        const float v = g_.pts[3 * static_cast<size_t>(k) + static_cast<size_t>(a)];
        b[a] = std::min(b[a], v);
        b[3 + a] = std::max(b[3 + a], v);
      }
    }
    made_[c] = 1;
    return b;
  }

 private:
  const CellGrid& g_;
  std::vector<float> box_;
  std::vector<char> made_;
};

// Joins two cells of the grid if any of their point pairs passes PCL's test
// (squared distance < r2, float): by the AABBs alone where they decide it.
struct CellJoiner {
  const CellGrid& g;
  UnionFind& uf;
  CellBoxes& boxes;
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
    const float* ba = boxes.of(a);
    const float* bb = boxes.of(b);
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

// build_grid's cells (start and point_index only) by sorting the cells'
// coordinates, for grids beyond 62 bits.
void cells_by_coordinates(const std::vector<Eigen::Vector3f>& points, double inv_cell, CellGrid* g) {
  const size_t n = points.size();
  std::vector<std::array<double, 3>> cell(n);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) cell[i][static_cast<size_t>(k)] = std::floor(static_cast<double>(points[i][k]) * inv_cell);
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto cell_of = [&](size_t k) { return cell[static_cast<size_t>(order[k])]; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cell[static_cast<size_t>(a)] < cell[static_cast<size_t>(b)]; });
  g->point_index.resize(n);
  g->start.clear();
  for (size_t k = 0; k < n; ++k) {
    g->point_index[k] = order[k];
    if (k == 0 || cell_of(k) != cell_of(k - 1)) g->start.push_back(static_cast<int>(k));
  }
  g->start.push_back(static_cast<int>(n));
}

// The cells of consecutive input points that pass PCL's test, joined: a
// scan's neighbouring returns, which are most of the edges that connect a
// cluster's cells. Every join is an edge of the neighbour graph, so the
// components are the same; join_neighbour_cells then finds most cell
// pairs already joined and looks at fewer points.
void unite_consecutive_points(const std::vector<Eigen::Vector3f>& points, const CellGrid& g, float r2, UnionFind* uf) {
  for (size_t i = 1; i < points.size(); ++i) {
    const int a = g.cell_of_point[i - 1], b = g.cell_of_point[i];
    if (a == b || !(dist2_flann(points[i - 1].data(), points[i].data()) < r2)) continue;
    const int ra = uf->find(a), rb = uf->find(b);
    if (ra != rb) uf->unite_roots(ra, rb);
  }
}

// The fast back end. Cells have edge s = tol / sqrt(3) * (1 - 1e-4), so any
// two points of one cell are closer than tol (always neighbours, with a wide
// margin over float rounding) and a neighbour can be at most 2 cells away per
// axis. Points are grouped by cell (build_grid); cells are the nodes of a
// union-find. Neighbouring cells in the half-space "after" a cell lie in 12
// rows of 5 consecutive keys plus the next 2 keys of the cell's own row; each
// row is found with a pointer that only moves forward while the cells are
// visited in key order (no lookup per neighbour). A cell pair is joined
// without looking at points if the AABBs are surely within tol, skipped if
// surely apart, otherwise on the first point pair passing PCL's exact test.
// Returns false (caller falls back to PCL) if |p| / cell exceeds 1e9 or the
// grid does not fit 62 bits.
bool fast_components(const std::vector<Eigen::Vector3f>& points, float tol_f, Components* out) {
  const size_t n = points.size();
  const float r2 = static_cast<float>(static_cast<double>(tol_f) * static_cast<double>(tol_f));
  if (!(r2 > 0.0f)) {
    // PCL finds no neighbour at all (not even the query point itself).
    out->label.resize(n);
    std::iota(out->label.begin(), out->label.end(), 0);
    out->size.assign(n, 1);
    return true;
  }
  const double r2d = static_cast<double>(r2);
  const double cell = static_cast<double>(tol_f) / std::sqrt(3.0) * (1.0 - 1e-4);
  const double inv = 1.0 / cell;

  CellGrid grid;
  if (!build_grid(points, inv, 2, &grid)) return false;

  UnionFind uf(grid.cell_key.size());
  unite_consecutive_points(points, grid, r2, &uf);
  const double far2 = r2d * (1.0 + 1e-5);
  const double near2 = r2d * (1.0 - 1e-5);
  CellBoxes boxes(grid);
  const CellJoiner try_join{grid, uf, boxes, r2, far2, near2};
  join_neighbour_cells(grid, neighbour_row_offsets(grid.dims[0], grid.dims[0] * grid.dims[1]), try_join);

  // Labels are the roots (the smallest cell of each component).
  const size_t cells = grid.cell_key.size();
  std::vector<int> root(cells);
  out->size.assign(cells, 0);
  for (size_t c = 0; c < cells; ++c) {
    root[c] = uf.find(static_cast<int>(c));
    out->size[static_cast<size_t>(root[c])] += static_cast<size_t>(grid.start[c + 1] - grid.start[c]);
  }
  out->label.resize(n);
  for (size_t i = 0; i < n; ++i) out->label[i] = root[static_cast<size_t>(grid.cell_of_point[i])];
  return true;
}

// summarize's sums, kept per cluster while the points go by in index order.
struct Summary {
  Vec3 sum = Vec3::Zero();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  Vec3 nearest = Vec3::Zero();
  double best = std::numeric_limits<double>::infinity();
  int points = 0;
  void add(const Eigen::Vector3f& p_f, const Vec3& sensor_W_m) {
    const Vec3 p = p_f.cast<double>();
    sum += p;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    const double d2 = (p - sensor_W_m).squaredNorm();
    if (d2 < best) {
      best = d2;
      nearest = p;
    }
    ++points;
  }
  PerceivedObstacle obstacle() const {
    PerceivedObstacle o;
    o.points = points;
    if (points == 0) return o;
    o.min_W_m = lo;
    o.max_W_m = hi;
    o.nearest_W_m = nearest;
    o.centroid_W_m = sum / static_cast<double>(points);
    return o;
  }
};

// summarize of every cluster of c, in one pass over the points.
std::vector<PerceivedObstacle> summaries(const std::vector<Eigen::Vector3f>& points, const Components& c,
                                         size_t min_points, size_t max_points, const Vec3& sensor_W_m) {
  size_t clusters = 0;
  const std::vector<int> cluster_of = cluster_of_label(c, min_points, max_points, &clusters);
  std::vector<Summary> sums(clusters);
  // A run of points of one cluster adds to a local copy of its sums (kept
  // in registers, not updated through memory point by point).
  const size_t n = points.size();
  for (size_t i = 0; i < n;) {
    const int k = cluster_of[static_cast<size_t>(c.label[i])];
    if (k < 0) {
      ++i;
      continue;
    }
    Summary run = sums[static_cast<size_t>(k)];
    for (; i < n && cluster_of[static_cast<size_t>(c.label[i])] == k; ++i) run.add(points[i], sensor_W_m);
    sums[static_cast<size_t>(k)] = run;
  }
  std::vector<PerceivedObstacle> out;
  out.reserve(clusters);
  for (const Summary& s : sums) out.push_back(s.obstacle());
  return out;
}

#if APFSIM_HAS_SIMD_LEVELS
APFSIM_AVX512_WARNINGS_OFF
// preprocess's point filter with AVX-512F, 16 points (48 floats) a step,
// while 16 are left: a point is kept if its three coordinates are finite
// (v - v == 0) and not its z < zmin, each float tested in place; the kept
// points' floats are compressed in registers and stored whole, in order.
// `out` has room for every input point (a step writes at most 48 floats
// from the kept count, which is at most the input count). Returns the
// points kept and the points read in *read.
APFSIM_TARGET_AVX512 size_t filter_points_avx512(const float* in, size_t n, float zmin, float* out, size_t* read) {
  constexpr std::uint64_t kFirst = 0x249249249249ull;  // bit 3p of every point p < 16
  const __m512 lo = _mm512_set1_ps(zmin), zero = _mm512_setzero_ps();
  size_t kept = 0, i = 0;
  for (; i + 16 <= n; i += 16) {
    __m512 v[3];
    std::uint64_t finite = 0, below = 0;
    for (int j = 0; j < 3; ++j) {
      v[j] = _mm512_loadu_ps(in + 3 * i + 16 * j);
      finite |= static_cast<std::uint64_t>(_mm512_cmp_ps_mask(_mm512_sub_ps(v[j], v[j]), zero, _CMP_EQ_OQ)) << (16 * j);
      below |= static_cast<std::uint64_t>(_mm512_cmp_ps_mask(v[j], lo, _CMP_LT_OQ)) << (16 * j);
    }
    const std::uint64_t all_finite = finite & (finite >> 1) & (finite >> 2);
    const std::uint64_t keep = _pext_u64(all_finite, kFirst) & ~_pext_u64(below >> 2, kFirst);
    const std::uint64_t floats = _pdep_u64(keep, kFirst) * 7;  // the three bits of every kept point
    float* o = out + 3 * kept;
    for (int j = 0; j < 3; ++j) {
      const auto m = static_cast<__mmask16>(floats >> (16 * j));
      _mm512_storeu_ps(o, _mm512_maskz_compress_ps(m, v[j]));
      o += __builtin_popcount(m);
    }
    kept += static_cast<size_t>(__builtin_popcountll(keep));
  }
  *read = i;
  return kept;
}
APFSIM_AVX512_WARNINGS_ON
#endif

// euclidean_clusters' checks: false if it gives no clusters; else the
// tolerance and point bounds as the back ends take them.
bool cluster_arguments(const std::vector<Eigen::Vector3f>& points, double tolerance_m, int min_points, int max_points,
                       float* tol_f, unsigned* min_p, unsigned* max_p) {
  *tol_f = static_cast<float>(tolerance_m);
  if (!(*tol_f > 0.0f) || !std::isfinite(*tol_f) || points.empty() || max_points < 0) return false;
  *min_p = static_cast<unsigned>(std::max(0, min_points));
  *max_p = static_cast<unsigned>(max_points);
  return true;
}

}  // namespace

std::vector<Eigen::Vector3f> preprocess(const std::vector<Eigen::Vector3f>& points_W, const ClusteringConfig& config,
                                        SimdLevel level) {
  // A finite point is kept unless its z < zmin (no finite z is below -inf).
  const float zmin =
      config.ground_removal ? static_cast<float>(config.ground_height_m) : -std::numeric_limits<float>::infinity();
  std::vector<Eigen::Vector3f> kept;
  size_t first = 0;  // the points the vector loop has read
#if APFSIM_HAS_SIMD_LEVELS
  if (simd_clamp(level) == SimdLevel::kAvx512 && points_W.size() >= 16) {
    // Vector3f's constructor leaves the coordinates as they are: the
    // resize writes nothing.
    kept.resize(points_W.size());
    kept.resize(filter_points_avx512(flat(points_W), points_W.size(), zmin, kept.data()->data(), &first));
  }
#else
  (void)level;
#endif
  kept.reserve(points_W.size());
  for (size_t i = first; i < points_W.size(); ++i) {
    const Eigen::Vector3f& p = points_W[i];
    if (finite3(p) && !(p.z() < zmin)) kept.push_back(p);
  }
  if (!(config.voxel_m > 0.0) || !std::isfinite(config.voxel_m) || kept.empty()) return kept;

  // Voxel filter: cell = floor(p / voxel_m); centroid per cell (its points
  // summed in input order); cells in order of their first point.
  const double inv = 1.0 / config.voxel_m;
  CellGrid grid;
  if (!build_grid(kept, inv, 0, &grid)) cells_by_coordinates(kept, inv, &grid);
  std::vector<std::pair<int, Eigen::Vector3f>> voxels;  // (first index, centroid)
  for (size_t c = 0; c + 1 < grid.start.size(); ++c) {
    const int first = grid.start[c], last = grid.start[c + 1];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = first; k < last; ++k) sum += kept[static_cast<size_t>(grid.point_index[static_cast<size_t>(k)])].cast<double>();
    voxels.emplace_back(grid.point_index[static_cast<size_t>(first)], (sum / static_cast<double>(last - first)).cast<float>());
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
  float tol_f = 0.0f;
  unsigned min_p = 0, max_p = 0;
  if (!cluster_arguments(points, tolerance_m, min_points, max_points, &tol_f, &min_p, &max_p)) return {};
  for (const auto& p : points) {
    if (!finite3(p)) return {};  // precondition violated (preprocess removes these)
  }
  Components components;
  if (backend == ClusteringBackend::kFast && fast_components(points, tol_f, &components)) {
    return collect(components, min_p, max_p);
  }
  // PCL, or a grid too large for 62-bit keys (absurd extent / tolerance ratio).
  return internal::pcl_euclidean_clusters(points, tol_f, min_p, max_p);
}

PerceivedObstacle summarize(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                            const Vec3& sensor_W_m) {
  Summary s;
  for (int i : indices) s.add(points[static_cast<size_t>(i)], sensor_W_m);
  return s.obstacle();
}

std::vector<PerceivedObstacle> cluster(const std::vector<Eigen::Vector3f>& points_W, const Vec3& sensor_W_m,
                                       const ClusteringConfig& config, ClusteringBackend backend) {
  const std::vector<Eigen::Vector3f> pts = preprocess(points_W, config);
  // euclidean_clusters' path, less its check for non-finite points (preprocess
  // keeps finite points only). The fast back end summarizes the clusters as
  // it meets their points, in index order: summarize's sums, in its order.
  float tol_f = 0.0f;
  unsigned min_p = 0, max_p = 0;
  if (!cluster_arguments(pts, config.tolerance_m, config.min_points, config.max_points, &tol_f, &min_p, &max_p)) {
    return {};
  }
  Components components;
  if (backend == ClusteringBackend::kFast && fast_components(pts, tol_f, &components)) {
    return summaries(pts, components, min_p, max_p, sensor_W_m);
  }
  // PCL, or a grid too large for 62-bit keys (absurd extent / tolerance ratio).
  const auto clusters = internal::pcl_euclidean_clusters(pts, tol_f, min_p, max_p);
  std::vector<PerceivedObstacle> out;
  out.reserve(clusters.size());
  for (const auto& c : clusters) out.push_back(summarize(pts, c, sensor_W_m));
  return out;
}

}  // namespace apfsim::perception
