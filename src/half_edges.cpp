// Half-edge pairing (half_edges.hpp): a counting sort of the half-edges on their smaller endpoint, then a
// match inside each bucket. No paper: the buckets are the usual sort-based edge pairing made linear.
//
// Matching is the part that computes: about 6 half-edges per bucket, whose sizes vary from one vertex to the
// next, so that the plain kernel's loops mispredict a branch or two per bucket. The AVX-512 kernel loads a
// whole bucket (up to 16 half-edges) into one register and finds every half-edge's earlier equal with one
// conflict-detection instruction (vpconflictd), then writes both twins of each pair with two masked scatters:
// no branch depends on the bucket's contents. Measured in docs/benchmarks.md.

#include "half_edges.hpp"

#include <algorithm>
#include <cassert>
#include <memory>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define RUGOSA_PAIRING_AVX512 1
#endif

namespace rugosa::detail {
namespace {

struct Keyed {
  Index hi;    // larger endpoint; the bucket is the smaller one
  Index half;  // half-edge id, | kSameWay when it runs from hi to the bucket's vertex
};
static_assert(sizeof(Keyed) == 8);

// Twins of the two half-edges a and b of one edge (ids with their kSameWay bits as keyed).
inline void write_pair(std::span<Index> twins, Index a, Index b) {
  const Index same_way = (a ^ b) & kSameWay ? 0 : kSameWay;
  twins[a & ~kSameWay] = (b & ~kSameWay) | same_way;
  twins[b & ~kSameWay] = (a & ~kSameWay) | same_way;
}

// Buckets [v0, v1) with the plain kernel; the first crowded edge found goes to `crowded` if that is unset.
void match_portable(Keyed* keys, const Index* offsets, Index v0, Index v1, std::span<Index> twins,
                    std::array<Index, 2>& crowded) {
  constexpr std::ptrdiff_t kSmallBucket = 12;
  for (Index v = v0; v < v1; ++v) {
    Keyed* first = keys + offsets[v];
    const std::ptrdiff_t n = offsets[v + 1] - offsets[v];
    if (n <= kSmallBucket) {
      // Each half-edge looks for a partner after it among the bucket's: a fixed pattern of comparisons, where
      // sorting about six random keys would mispredict a branch at every other step.
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        const Index hi = first[i].hi;
        std::ptrdiff_t partner = i;
        int count = 0;
        for (std::ptrdiff_t j = 0; j < n; ++j) {
          const bool same = first[j].hi == hi;
          count += same;
          partner = same && j > i ? j : partner;
        }
        if (count == 2 && partner != i) {
          write_pair(twins, first[i].half, first[partner].half);
        } else if (count > 2 && crowded[0] == kInvalidIndex) {
          crowded = {v, hi};
        }
      }
      continue;
    }
    // A large bucket (at a vertex of high valence) is sorted.
    std::sort(first, first + n, [](const Keyed& a, const Keyed& b) { return a.hi < b.hi; });
    for (Keyed *run = first, *last = first + n; run != last;) {
      Keyed* run_end = run + 1;
      while (run_end != last && run_end->hi == run->hi) ++run_end;
      if (run_end - run == 2) {
        write_pair(twins, run[0].half, run[1].half);
      } else if (run_end - run > 2 && crowded[0] == kInvalidIndex) {
        crowded = {v, run->hi};
      }
      run = run_end;
    }
  }
}

#ifdef RUGOSA_PAIRING_AVX512
constexpr Index kSimdBucket = 16;

// GCC 12's intrinsics make "undefined" registers by self-initialisation: -Wmaybe-uninitialized flags it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// Buckets [v0, v1) with AVX-512 F and CD; buckets of more than 16 half-edges go to the plain kernel.
[[gnu::target("avx512f,avx512cd")]] void match_avx512(Keyed* keys, const Index* offsets, Index v0, Index v1,
                                                      std::span<Index> twins, std::array<Index, 2>& crowded) {
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  // Unused lanes get distinct keys above any vertex id (ids stay below kSameWay).
  const __m512i unused = _mm512_or_si512(lanes, _mm512_set1_epi32(static_cast<int>(kSameWay)));
  const __m512i even = _mm512_slli_epi32(lanes, 1), odd = _mm512_add_epi32(even, _mm512_set1_epi32(1));
  const __m512i same_way = _mm512_set1_epi32(static_cast<int>(kSameWay));
  const __m512i thirty_one = _mm512_set1_epi32(31);
  Index* out = twins.data();
  for (Index v = v0; v < v1; ++v) {
    const Index offset = offsets[v], n = offsets[v + 1] - offset;
    if (n > kSimdBucket) {
      match_portable(keys, offsets, v, v + 1, twins, crowded);
      continue;
    }
    const auto used = static_cast<__mmask16>((1u << n) - 1);
    // Masked loads: nothing is read past the bucket's end.
    const __m512i a = _mm512_maskz_loadu_epi64(static_cast<__mmask8>(used), keys + offset);
    const __m512i b = _mm512_maskz_loadu_epi64(static_cast<__mmask8>(used >> 8), keys + offset + 8);
    const __m512i hi = _mm512_mask_blend_epi32(used, unused, _mm512_permutex2var_epi32(a, even, b));
    const __m512i half = _mm512_permutex2var_epi32(a, odd, b);
    // Lane i's bit j: lane j < i has the same key. A lane with one such bit is the second of a pair; with
    // more, its edge is crowded.
    const __m512i earlier = _mm512_conflict_epi32(hi);
    const __mmask16 second = _mm512_test_epi32_mask(earlier, earlier);
    const __m512i lowest = _mm512_and_si512(earlier, _mm512_sub_epi32(_mm512_setzero_si512(), earlier));
    if (const __mmask16 more = _mm512_mask_cmpneq_epi32_mask(second, lowest, earlier); more != 0) {
      if (crowded[0] == kInvalidIndex)
        crowded = {v, keys[offset + static_cast<Index>(__builtin_ctz(more))].hi};
      continue;
    }
    const __m512i partner =
        _mm512_permutexvar_epi32(_mm512_sub_epi32(thirty_one, _mm512_lzcnt_epi32(earlier)), half);
    const __m512i flag = _mm512_andnot_si512(_mm512_xor_si512(half, partner), same_way);
    const __m512i mine = _mm512_andnot_si512(same_way, half), theirs = _mm512_andnot_si512(same_way, partner);
    _mm512_mask_i32scatter_epi32(out, second, mine, _mm512_or_si512(theirs, flag), 4);
    _mm512_mask_i32scatter_epi32(out, second, theirs, _mm512_or_si512(mine, flag), 4);
  }
}

#pragma GCC diagnostic pop

bool cpu_has_avx512() {
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd");
  return has;
}
#endif

}  // namespace

bool pairing_has_simd_kernel() {
#ifdef RUGOSA_PAIRING_AVX512
  return cpu_has_avx512();
#else
  return false;
#endif
}

CrowdedEdges pair_half_edges(std::span<const Triangle> tris, Index nv, std::span<Index> corners_at,
                             std::span<Index> twins, PairingKernel kernel) {
  struct Count {
    Index bucket;  // half-edges whose smaller endpoint is the vertex, then the part's cursor into them
    Index corner;  // faces at the vertex
  };
  assert(corners_at.size() == nv && tris.size() <= kMaxPairedFaces && twins.size() == 3 * tris.size());
  const Index nf = static_cast<Index>(tris.size());
  const bool parallel = nf >= (Index{1} << 16);
  CrowdedEdges crowded{{{kInvalidIndex, kInvalidIndex}, {kInvalidIndex, kInvalidIndex}}};
  // A counting sort of the half-edges on their smaller endpoint, each half of the faces counted and placed by
  // its own thread (a bucket holds the first half's half-edges, then the second's: face order), then each
  // half of the buckets matched by its own thread.
  auto faces_of = [nf](int part) {
    return std::array<Index, 2>{part == 0 ? 0 : nf / 2, part == 0 ? nf / 2 : nf};
  };
  std::array<std::vector<Count>, 2> counts;
  run_two_parts(parallel, [&](int part) {
    counts[part].assign(nv, Count{0, 0});
    Count* c = counts[part].data();
    const auto [first, last] = faces_of(part);
    for (Index f = first; f < last; ++f) {
      const Triangle& t = tris[f];
      for (int k = 0; k < 3; ++k) {
        ++c[t[k]].corner;
        ++c[std::min(t[k], t[(k + 1) % 3])].bucket;
      }
    }
  });
  std::vector<Index> offsets(std::size_t{nv} + 1);
  Index sum = 0;
  for (Index v = 0; v < nv; ++v) {
    Count &c0 = counts[0][v], &c1 = counts[1][v];
    offsets[v] = sum;
    corners_at[v] = c0.corner + c1.corner;
    sum += std::exchange(c0.bucket, sum);
    sum += std::exchange(c1.bucket, sum);
  }
  offsets[nv] = sum;
  const auto keys = std::make_unique_for_overwrite<Keyed[]>(sum);
  run_two_parts(parallel, [&](int part) {
    Count* c = counts[part].data();
    const auto [first, last] = faces_of(part);
    for (Index f = first; f < last; ++f)
      for (int k = 0; k < 3; ++k) {
        const Index a = tris[f][k], b = tris[f][(k + 1) % 3];
        keys[c[std::min(a, b)].bucket++] = {std::max(a, b),
                                            (3 * f + static_cast<Index>(k)) | (a > b ? kSameWay : 0)};
      }
  });
  std::array<std::vector<Count>, 2>().swap(counts);
  const Index split = parallel ? nv / 2 : nv;
  auto match = match_portable;
#ifdef RUGOSA_PAIRING_AVX512
  if (kernel == PairingKernel::fastest && cpu_has_avx512()) match = match_avx512;
#else
  (void)kernel;
#endif
  run_two_parts(parallel, [&](int part) {
    match(keys.get(), offsets.data(), part == 0 ? 0 : split, part == 0 ? split : nv, twins, crowded[part]);
  });
  return crowded;
}

}  // namespace rugosa::detail
