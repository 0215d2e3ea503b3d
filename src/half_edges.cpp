// Half-edge pairing (half_edges.hpp): a counting sort of the half-edges on their smaller endpoint, then a
// match inside each bucket. No paper: the buckets are the usual sort-based edge pairing made linear.
//
// Matching is the part that computes: about 6 half-edges per bucket, whose sizes vary from one vertex to the
// next, so that the plain kernel's loops mispredict a branch or two per bucket. The AVX-512 kernel loads a
// whole bucket (up to 16 half-edges) into one register and finds each half-edge's partner with two
// conflict-detection instructions (vpconflictd: the earlier lanes with the same key, then the later ones),
// then stores the bucket's twins at its own slots with one masked store, for each half-edge to fetch from its
// slot afterwards: no branch depends on the bucket's contents, and no write goes to a scattered place (the
// scattered writes cost the first version, with two masked scatters, twice its arithmetic). The plain kernel
// writes each twin at its half-edge. Measured in docs/benchmarks.md.

#include "half_edges.hpp"

#include <algorithm>
#include <cassert>
#include <memory>
#include <numeric>
#include <vector>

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
constexpr Index kNoTwin = kInvalidIndex;

// The twin of half-edge `mine` when `theirs` is its partner (ids with their kSameWay bits as keyed): theirs,
// with kSameWay when both run the same way.
inline Index twin_value(Index mine, Index theirs) {
  return (theirs & ~kSameWay) | ((mine ^ theirs) & kSameWay ? 0 : kSameWay);
}

// Twins of the two half-edges a and b of one edge.
inline void write_pair(std::span<Index> twins, Index a, Index b) {
  twins[a & ~kSameWay] = twin_value(a, b);
  twins[b & ~kSameWay] = twin_value(b, a);
}

// A large bucket (at a vertex of high valence), by a sort: its twins written at its own slots (out[i] for
// keys[i]; kNoTwin: none). The first crowded edge found goes to `crowded` if that is unset.
void match_by_sort(const Keyed* keys, Index n, Index* out, Index v, std::array<Index, 2>& crowded) {
  std::vector<Index> sorted(n);  // positions, by key
  std::iota(sorted.begin(), sorted.end(), Index{0});
  std::sort(sorted.begin(), sorted.end(), [&](Index a, Index b) { return keys[a].hi < keys[b].hi; });
  for (auto run = sorted.begin(); run != sorted.end();) {
    auto run_end = run + 1;
    while (run_end != sorted.end() && keys[*run_end].hi == keys[*run].hi) ++run_end;
    for (auto i = run; i != run_end; ++i) out[*i] = kNoTwin;
    if (run_end - run == 2) {
      out[run[0]] = twin_value(keys[run[0]].half, keys[run[1]].half);
      out[run[1]] = twin_value(keys[run[1]].half, keys[run[0]].half);
    } else if (run_end - run > 2 && crowded[0] == kInvalidIndex) {
      crowded = {v, keys[*run].hi};
    }
    run = run_end;
  }
}

// Buckets [v0, v1) with the plain kernel; the first crowded edge found goes to `crowded` if that is unset.
void match_portable(const Keyed* keys, const Index* offsets, Index v0, Index v1, std::span<Index> twins,
                    std::array<Index, 2>& crowded) {
  constexpr std::ptrdiff_t kSmallBucket = 12;
  std::vector<Index> large;  // a large bucket's twins, by slot
  for (Index v = v0; v < v1; ++v) {
    const Keyed* first = keys + offsets[v];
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
    large.resize(static_cast<std::size_t>(n));
    match_by_sort(first, static_cast<Index>(n), large.data(), v, crowded);
    for (std::ptrdiff_t i = 0; i < n; ++i)
      twins[first[i].half & ~kSameWay] = large[static_cast<std::size_t>(i)];
  }
}

#ifdef RUGOSA_PAIRING_AVX512
constexpr Index kSimdBucket = 16;

// GCC 12's intrinsics make "undefined" registers by self-initialisation: -Wmaybe-uninitialized flags it.
#pragma GCC diagnostic push
#ifndef __clang__
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// Buckets [v0, v1) with AVX-512 F and CD: as match_portable, but each bucket's twins are written at its own
// slots (out[s] for keys[s]; kNoTwin: none), with one masked store: in order, where writing each twin at its
// half-edge would be a scattered write.
[[gnu::target("avx512f,avx512cd")]] void match_avx512(const Keyed* keys, const Index* offsets, Index v0,
                                                      Index v1, Index* out, std::array<Index, 2>& crowded) {
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i reversed = _mm512_sub_epi32(_mm512_set1_epi32(15), lanes);
  // Unused lanes get distinct keys above any vertex id (ids stay below kSameWay).
  const __m512i unused = _mm512_or_si512(lanes, _mm512_set1_epi32(static_cast<int>(kSameWay)));
  const __m512i even = _mm512_slli_epi32(lanes, 1), odd = _mm512_add_epi32(even, _mm512_set1_epi32(1));
  const __m512i same_way = _mm512_set1_epi32(static_cast<int>(kSameWay));
  const __m512i no_twin = _mm512_set1_epi32(static_cast<int>(kNoTwin));
  const __m512i thirty_one = _mm512_set1_epi32(31), sixteen = _mm512_set1_epi32(16);
  for (Index v = v0; v < v1; ++v) {
    const Index offset = offsets[v], n = offsets[v + 1] - offset;
    if (n > kSimdBucket) {
      match_by_sort(keys + offset, n, out + offset, v, crowded);
      continue;
    }
    const auto used = static_cast<__mmask16>((1u << n) - 1);
    // Masked loads and store: nothing is read or written past the bucket's end.
    const __m512i a = _mm512_maskz_loadu_epi64(static_cast<__mmask8>(used), keys + offset);
    const __m512i b = _mm512_maskz_loadu_epi64(static_cast<__mmask8>(used >> 8), keys + offset + 8);
    const __m512i hi = _mm512_mask_blend_epi32(used, unused, _mm512_permutex2var_epi32(a, even, b));
    const __m512i half = _mm512_permutex2var_epi32(a, odd, b);
    // Lane i's bit j: lane j < i has the same key (vpconflictd); in `later`, lane 15 - j > i has it (the same
    // on the lanes reversed). One such lane in all: a partner; more: a crowded edge.
    const __m512i earlier = _mm512_conflict_epi32(hi);
    const __m512i later =
        _mm512_permutexvar_epi32(reversed, _mm512_conflict_epi32(_mm512_permutexvar_epi32(reversed, hi)));
    const __m512i both = _mm512_or_si512(earlier, later);
    const __mmask16 paired = _mm512_test_epi32_mask(both, both);
    const __m512i lowest = _mm512_and_si512(both, _mm512_sub_epi32(_mm512_setzero_si512(), both));
    if (const __mmask16 more = _mm512_mask_cmpneq_epi32_mask(paired, lowest, both); more != 0) {
      if (crowded[0] == kInvalidIndex)
        crowded = {v, keys[offset + static_cast<Index>(__builtin_ctz(more))].hi};
      continue;
    }
    const __mmask16 second = _mm512_test_epi32_mask(earlier, earlier);
    // The partner's lane: j for the earlier one's bit j, 15 - j for the later one's.
    const __m512i from_earlier = _mm512_sub_epi32(thirty_one, _mm512_lzcnt_epi32(earlier));
    const __m512i from_later = _mm512_sub_epi32(_mm512_lzcnt_epi32(later), sixteen);
    const __m512i partner =
        _mm512_permutexvar_epi32(_mm512_mask_blend_epi32(second, from_later, from_earlier), half);
    const __m512i flag = _mm512_andnot_si512(_mm512_xor_si512(half, partner), same_way);
    const __m512i twin = _mm512_or_si512(_mm512_andnot_si512(same_way, partner), flag);
    _mm512_mask_storeu_epi32(out + offset, used, _mm512_mask_blend_epi32(paired, no_twin, twin));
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
#ifdef RUGOSA_PAIRING_AVX512
  const bool simd = kernel == PairingKernel::fastest && cpu_has_avx512();
#else
  const bool simd = false;
  (void)kernel;
#endif
  // With the AVX-512 kernel, twins[h] holds half-edge h's slot until the matching is done.
  const auto keys = std::make_unique_for_overwrite<Keyed[]>(sum);
  auto place = [&]<bool kKeepSlots>(int part) {
    Count* c = counts[part].data();
    const auto [first, last] = faces_of(part);
    for (Index f = first; f < last; ++f)
      for (int k = 0; k < 3; ++k) {
        const Index a = tris[f][k], b = tris[f][(k + 1) % 3], h = 3 * f + static_cast<Index>(k);
        const Index slot = c[std::min(a, b)].bucket++;
        keys[slot] = {std::max(a, b), h | (a > b ? kSameWay : 0)};
        if constexpr (kKeepSlots) twins[h] = slot;
      }
  };
  run_two_parts(parallel,
                [&](int part) { simd ? place.operator()<true>(part) : place.operator()<false>(part); });
  std::array<std::vector<Count>, 2>().swap(counts);
  const Index split = parallel ? nv / 2 : nv;
  auto vertices_of = [&](int part) {
    return std::array<Index, 2>{part == 0 ? 0 : split, part == 0 ? split : nv};
  };
#ifdef RUGOSA_PAIRING_AVX512
  if (simd) {
    // Each bucket's twins are written at its own slots, then each half-edge takes its twin from its slot:
    // reads in face order from nearby slots, where the kernel's scattered writes of each twin at its
    // half-edge stalled.
    const auto twin_at = std::make_unique_for_overwrite<Index[]>(sum);
    run_two_parts(parallel, [&](int part) {
      const auto [v0, v1] = vertices_of(part);
      match_avx512(keys.get(), offsets.data(), v0, v1, twin_at.get(), crowded[part]);
    });
    if (any_crowded(crowded)) return crowded;  // a crowded bucket stored no twins: nothing to fetch
    for_two_halves(twins.size(), std::size_t{1} << 16, [&](std::size_t first, std::size_t last) {
      for (std::size_t h = first; h < last; ++h) twins[h] = twin_at[twins[h]];
    });
    return crowded;
  }
#endif
  for_two_halves(twins.size(), std::size_t{1} << 16, [&](std::size_t first, std::size_t last) {
    std::fill(twins.begin() + static_cast<std::ptrdiff_t>(first),
              twins.begin() + static_cast<std::ptrdiff_t>(last), kNoTwin);
  });
  run_two_parts(parallel, [&](int part) {
    const auto [v0, v1] = vertices_of(part);
    match_portable(keys.get(), offsets.data(), v0, v1, twins, crowded[part]);
  });
  return crowded;
}

}  // namespace rugosa::detail
