// Fuzz target for what runs after reading (libFuzzer): validation, hierarchy recovery, the lifting transform
// and the whole segmentation, on small meshes (at most 4,096 faces, so that each input runs in milliseconds).
// The first byte picks the prediction, the update and where the mesh comes from: an OFF file (the rest of the
// input), or the built-in patch or torus at two levels with every coordinate taken from the rest of the input
// as raw doubles (non-finite ones as 0), so that valid connectivity meets any geometry: coincident, collinear
// and folded faces, magnitudes from denormals to 1e308. rugosa::Error
// (MeshError, NotSemiRegular, InputError) is an answer; anything else, an InvalidArgument included (every
// option passed here is valid), is a bug. Invariants checked on the way:
// - a recovered hierarchy's finest level has the input's faces, each coarser level a quarter of them;
// - synthesis gives the analysis's input back bit for bit, where every coordinate is a small integer (then
//   x - P is a double for the midpoint and Butterfly predictions, whose weights are dyadic);
// - every input face gets a label at every level, within the level's regions.

#include "fuzz_support.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/segment.hpp>
#include <rugosa/validation.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace {

using namespace rugosa;

using fuzz::check;

bool small_integer_coordinates(const TriangleMesh& mesh) {
  for (const Vec3& p : mesh.positions)
    for (int c = 0; c < 3; ++c)
      if (std::fabs(p[c]) > 1024 || p[c] != std::floor(p[c])) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t selector = data[0];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  TriangleMesh mesh;
  const int source = (selector / 6) % 3;  // 0: OFF, 1: patch, 2: torus
  if (source == 0) {
    try {
      mesh = read_mesh_from_memory(bytes, "fuzz", {.format = MeshFormat::Off}).mesh;
    } catch (const InputError&) {
      return 0;
    }
  } else {
    static const TriangleMesh patch = make_example(ExampleShape::Patch, {.levels = 2}).mesh;
    static const TriangleMesh torus = make_example(ExampleShape::Torus, {.levels = 2}).mesh;
    mesh = source == 1 ? patch : torus;
    if (!fuzz::positions_from_bytes(mesh, bytes)) return 0;
  }
  if (mesh.num_faces() > 4096 || mesh.num_vertices() > 4096) return 0;
  (void)validate(mesh);
  constexpr Prediction kPredictions[] = {Prediction::Midpoint, Prediction::Butterfly, Prediction::Zorin};
  const Prediction predict = kPredictions[selector % 3];
  const Update update =
      (selector / 3) % 2 == 1 && predict == Prediction::Midpoint ? Update::Mean : Update::None;
  try {
    const SubdivisionHierarchy h = recover_hierarchy(mesh);
    if (h.depth() == 0) return 0;
    check(h.levels[h.depth()].triangles.size() == mesh.triangles.size(), "the finest level lost faces");
    for (int j = 0; j < h.depth(); ++j)
      check(4 * h.levels[j].triangles.size() == h.levels[j + 1].triangles.size(), "a level is not a quarter");
    const LiftingTransform t(h, {.predict = predict, .update = update});
    const std::vector<Vec3> x = level_ordered_positions(h, mesh);
    const std::vector<Vec3> back = t.synthesize(t.analyze(x));
    check(back.size() == x.size(), "synthesis changed the vertex count");
    if (update == Update::None && predict != Prediction::Zorin && small_integer_coordinates(mesh))
      check(back == x, "synthesis is not exact");
    SegmentOptions options;
    options.lifting = {.predict = predict, .update = update};
    const Segmentation s = segment(mesh, options);
    check(static_cast<int>(s.levels.size()) == h.depth(), "not one segmentation per level");
    for (const LevelSegmentation& level : s.levels) {
      const std::vector<int> labels = labels_on_input(s, level);
      check(labels.size() == mesh.triangles.size(), "not one label per input face");
      const int regions = level.merged.regions.count;
      for (int label : labels) check(label >= 0 && label < regions, "a label outside the regions");
    }
  } catch (const Error&) {
    return 0;
  }
  return 0;
}
