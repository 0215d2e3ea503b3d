// rugosa segment: the whole pipeline, one segmentation per analysis level, carried to the input mesh.

#include "commands.hpp"
#include "figures.hpp"
#include "remesh_report.hpp"
#include "report.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/io.hpp>
#include <rugosa/output_folder.hpp>
#include <rugosa/render.hpp>
#include <rugosa/segment.hpp>
#include <rugosa/validation.hpp>
#include <rugosa/wavelet_io.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fmt/format.h>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <thread>

namespace rugosa::cli {
namespace {

struct SegmentSettings {
  std::string mesh, dir, level = "all", predict = "midpoint", update = "none", merge_descriptor = "roughness";
  std::vector<std::string> features = {"log_norm", "angle_half"};
  std::vector<double> weights;
  std::string clusters = "2";  // K, or auto
  int regions = 10, color_level = -1;
  double min_region_area = MergeOptions{}.min_area_fraction;
  std::string classify = "absolute";
  std::string coefficient_scale = "local";
  bool paper = false;  // --paper: paper_segment_options()
  double rough_above = SegmentOptions{}.rough_above;
  std::uint64_t seed = 1;
  double threshold = -1;
  bool auto_threshold = false, snapshots = false, report = false, remesh = false, overwrite = false, triangulate = false,
       force_remesh = false;
  RemeshFlags remesh_flags;
  std::string remeshed;  // --remeshed FILE: an earlier remeshing of the mesh
  bool features_given = false;
  std::string up = "+Y";  // of the report's viewer
  std::vector<double> view = kDefaultView;  // yaw, pitch[, roll] in degrees
};

// One picture per view of a level: regions, K-means classes (blue = smoothest), and every kept measure.
void write_level_snapshots(const std::filesystem::path& ldir, const LevelSegmentation& L, const MeshAttributes& a,
                           const RenderOptions& view) {
  write_png(ldir / "snapshot.png", render(L.mesh, a.face_colors, {}, view));
  std::vector<Rgb> colors(L.mesh.num_vertices());
  const int K = std::max(2, L.clustering.count);
  for (Index v = 0; v < L.mesh.num_vertices(); ++v)
    colors[v] = color_scale(static_cast<double>(L.clustering.label[v]) / (K - 1));
  write_png(ldir / "snapshot-classes.png", render(L.mesh, {}, colors, view));
  for (std::size_t m = 0; m < L.measures.size(); ++m) {
    const auto& values = L.measure_values[m];
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    const double span = *hi > *lo ? *hi - *lo : 1.0;
    for (Index v = 0; v < L.mesh.num_vertices(); ++v) colors[v] = color_scale((values[v] - *lo) / span);
    write_png(ldir / fmt::format("snapshot-{}.png", measure_name(L.measures[m])), render(L.mesh, {}, colors, view));
  }
}

// "smooth" and "rough" for two classes; "smoothest", "rough 1"... "roughest" for more.
std::string class_name(int c, int K) {
  if (K <= 1) return "all";
  if (K == 2) return c == 0 ? "smooth" : "rough";
  if (c == 0) return "smoothest";
  if (c == K - 1) return "roughest";
  return fmt::format("class {} of {}", c, K);
}

void run_segment(const SegmentSettings& s) {
  if (s.threshold >= 0 && s.auto_threshold)
    throw InvalidArgument("--threshold and --auto-threshold: give one threshold, not both");
  prepare_output_folder(s.dir, s.overwrite);
  const auto start = std::chrono::steady_clock::now();
  const MeshFile file = read_mesh(s.mesh, {.triangulate = s.triangulate});
  const double seconds_read = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // With --remesh the pipeline runs on a semi-regular remeshing, and the labels come back to the original.
  // Without, segment() checks that the mesh is manifold, on the half-edges its hierarchy recovery builds.
  std::optional<RemeshResult> remeshed;
  double seconds_remesh = 0;
  if (!s.remeshed.empty() && (s.remesh || s.force_remesh))
    throw InvalidArgument("--remeshed and --remesh: --remeshed reuses a remeshing, --remesh makes one; give one");
  bool remesh = s.remesh || s.force_remesh;
  if (s.remesh && !s.force_remesh) {
    // A mesh that already has levels is segmented as it is: remeshing would only blur it. A mesh recovery
    // refuses is left to the remeshing, whose message names the file.
    int levels = 0;
    try {
      levels = recover_hierarchy(file.mesh).depth();
    } catch (const MeshError&) {
    }
    if (levels > 0) {
      std::fprintf(stderr, "rugosa: %s is already semi-regular (%d subdivision levels): segmenting it as it is "
                           "(--force-remesh remeshes it anyway)\n", s.mesh.c_str(), levels);
      remesh = false;
    }
  }
  if (remesh) {
    const auto t0 = std::chrono::steady_clock::now();
    const TriangleMesh input = remesh_input(file, s.mesh, s.remesh_flags);
    remeshed = remesh_with_progress(input, file, s.mesh, s.remesh_flags.options());
    seconds_remesh = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } else if (!s.remeshed.empty()) {
    remeshed = reuse_remeshing(file.mesh, s.remeshed, s.triangulate);
  }
  const TriangleMesh& mesh = remeshed ? remeshed->mesh : file.mesh;
  // --paper: the paper's merging (the rest of it is in the settings, so that flags given beside it win).
  SegmentOptions o = s.paper ? paper_segment_options() : SegmentOptions{};
  o.lifting.predict = parse_prediction(s.predict);
  o.lifting.update = parse_update(s.update);
  o.features.clear();
  // On a remeshing the details lie along the normal, so the polar angle says nothing: by default, the norm alone.
  if (remeshed && !s.features_given) o.features.push_back(Measure::LogNorm);
  else
    for (const auto& f : s.features) o.features.push_back(parse_measure(f));
  o.weights = s.weights;
  o.auto_clusters = s.clusters == "auto";
  o.kmeans.clusters = o.auto_clusters ? 3 : std::stoi(s.clusters);  // auto: K from 1 to 3
  o.kmeans.seed = s.seed;
  o.merge.target_regions = s.regions;
  o.merge.threshold = s.threshold;
  o.merge.automatic_threshold = s.auto_threshold;
  o.merge.min_area_fraction = s.min_region_area;
  o.classify = parse_classification(s.classify);
  o.roughness.scale = parse_coefficient_scale(s.coefficient_scale);
  o.rough_above = s.rough_above;
  // The absolute scale is kept beside the other measures, so that every region has its absolute roughness.
  o.kept_measures.push_back(Measure::NormalRoughness);
  o.merge_descriptor = parse_merge_descriptor(s.merge_descriptor);
  if (s.level != "all") {
    try {
      o.levels = {std::stoi(s.level)};
    } catch (...) {
      throw InvalidArgument("--level must be a level number or all, not '" + s.level + "'");
    }
  }
  const bool verbose = mesh.num_faces() >= 100000;
  if (verbose) std::fprintf(stderr, "rugosa: segmenting %u faces...\n", mesh.num_faces());
  Segmentation seg;
  try {
    seg = segment(mesh, o);
  } catch (const NotSemiRegular& e) {
    if (mesh.num_faces() == 0) throw MeshError(s.mesh + ": " + e.what());
    throw MeshError(s.mesh + ": " + e.what() + "; rerun with --remesh to segment a semi-regular remeshing of it");
  } catch (const MeshError& e) {
    // Recovery's manifold test speaks of vertices and faces from 0: say it again as the file counts them.
    if (!remeshed && dynamic_cast<const NotManifold*>(&e))
      if (const ValidationReport r = validate(file.mesh, first_index_of(file.format)); !r.manifold())
        throw NotManifold(s.mesh, r.first_problem, r.repairable());
    throw MeshError(s.mesh + ": " + e.what());
  }
  const int J = seg.hierarchy.depth();
  // The report's recovered depth is the one segment() found: no second recovery.
  const nlohmann::ordered_json remesh_json = remeshed ? remesh_report(file.mesh, *remeshed, s.remesh_flags.targets(file.mesh.num_faces()), J) : nullptr;
  if (remeshed && !remesh_json["missed_targets"].empty())
    check_targets(remesh_json, s.remeshed.empty() ? s.mesh : s.remeshed, s.remesh_flags);
  int color_level = s.color_level >= 0 ? s.color_level : std::max(0, J - 2);
  bool have_color_level = false;
  for (const auto& L : seg.levels) have_color_level |= L.level == color_level;
  if (!have_color_level && s.color_level >= 0)
    throw InvalidArgument(fmt::format("--color-level {}: {} has analysis levels 0 to {}{}", s.color_level, s.mesh,
                                      J - 1, o.levels.empty() ? "" : fmt::format(", and --level {} segments only that one", s.level)));
  if (!have_color_level) color_level = seg.levels.back().level;

  write_folder(s.dir, [&](const std::filesystem::path& tmp) {
    const auto write_start = std::chrono::steady_clock::now();
    nlohmann::ordered_json summary;
    summary["input"] = s.mesh;
    summary["faces"] = mesh.num_faces();  // of the mesh segmented: the input, or its remeshed copy
    if (remeshed) {
      summary["original_faces"] = file.mesh.num_faces();
      summary["remeshed_faces"] = mesh.num_faces();
      summary["remesh"] = remesh_json;
      write_mesh(tmp / "remeshed.ply", mesh);
    }
    summary["subdivision_levels"] = J;
    // Those used: on a remeshing the default differs from --features, and the absolute scale has its own.
    std::vector<std::string> features;
    if (o.classify == Classification::Absolute) features.push_back(measure_name(Measure::NormalRoughness));
    else
      for (const Measure m : o.features) features.push_back(measure_name(m));
    summary["parameters"] = {{"predict", s.predict}, {"update", s.update}, {"features", features},
                             {"weights", s.weights}, {"clusters", o.auto_clusters ? nlohmann::ordered_json("auto") : nlohmann::ordered_json(o.kmeans.clusters)}, {"regions", s.regions},
                             {"threshold", s.threshold >= 0 ? nlohmann::ordered_json(s.threshold) : nlohmann::ordered_json()},
                             {"auto_threshold", s.auto_threshold},
                             {"merge_descriptor", s.merge_descriptor}, {"seed", s.seed}, {"classify", s.classify},
                             {"rough_above", s.classify == "absolute" ? nlohmann::ordered_json(s.rough_above) : nlohmann::ordered_json()},
                             {"coefficient_scale", s.coefficient_scale}, {"paper", s.paper},
                             {"color_level", color_level}};
    summary["seconds"] = {{"read", seconds_read}, {"hierarchy", seg.seconds_hierarchy}, {"analysis", seg.seconds_analysis}};
    if (remeshed) summary["seconds"]["remesh"] = seconds_remesh;
    // One camera for every picture of the run: the front of the mesh segmented.
    const RenderOptions view = snapshot_view(mesh, s.up, s.view);
    // The input coloured by one level (the largest file), written on a second thread beside the levels' files.
    auto write_input_coloured = [&] {
      const LevelSegmentation& L =
          *std::find_if(seg.levels.begin(), seg.levels.end(), [&](const auto& l) { return l.level == color_level; });
      const auto colors = region_colors(L.merged.borders, L.merged.regions.count, s.seed);
      MeshAttributes in;
      std::vector<int> on_input = labels_on_input(seg, L);
      in.face_colors.reserve(on_input.size());
      for (int r : on_input) in.face_colors.push_back(colors[r]);
      in.face_integers.push_back({"label", std::move(on_input)});
      // With --remesh the mesh segmented is the remeshed copy; "input" is the user's file otherwise.
      const std::string coloured = remeshed ? "remeshed-segmented" : "input-segmented";
      write_mesh(tmp / (coloured + ".ply"), mesh, in);
      if (s.snapshots) write_png(tmp / (coloured + ".png"), render(mesh, in.face_colors, {}, view));
      if (remeshed) {
        // Each original face takes the label of the remeshed surface nearest to its centroid.
        const std::vector<int> back = transfer_face_labels(mesh, in.face_integers[0].values, file.mesh);
        MeshAttributes orig;
        for (int r : back) orig.face_colors.push_back(colors[r]);
        orig.face_integers.push_back({"label", std::vector<std::int32_t>(back.begin(), back.end())});
        write_mesh(tmp / "original-segmented.ply", file.mesh, orig);
        write_labels(tmp / "labels-on-original.seg", orig.face_integers[0].values);
        if (s.snapshots) write_png(tmp / "original-segmented.png", render(file.mesh, orig.face_colors, {}, view));
      }
    };
    std::exception_ptr input_error;
    std::thread input_writer([&] {
      try {
        write_input_coloured();
      } catch (...) {
        input_error = std::current_exception();
      }
    });
    // Joined on every way out of the levels' loop, then its error (if any) is rethrown.
    struct Join {
      std::thread& t;
      ~Join() {
        if (t.joinable()) t.join();
      }
    } join{input_writer};
    nlohmann::ordered_json levels = nlohmann::ordered_json::array();
    for (const LevelSegmentation& L : seg.levels) {
      const std::filesystem::path ldir = tmp / fmt::format("level{}", L.level);
      std::filesystem::create_directories(ldir);
      const auto colors = region_colors(L.merged.borders, L.merged.regions.count, s.seed);
      MeshAttributes a;
      std::vector<std::int32_t> labels(L.merged.regions.face_region.begin(), L.merged.regions.face_region.end());
      for (int r : labels) a.face_colors.push_back(colors[r]);
      a.face_integers.push_back({"label", labels});
      for (std::size_t m = 0; m < L.measures.size(); ++m)
        a.vertex_scalars.push_back({measure_name(L.measures[m]), L.measure_values[m]});
      a.vertex_integers.push_back({"class", std::vector<std::int32_t>(L.clustering.label.begin(), L.clustering.label.end())});
      write_mesh(ldir / "mesh.ply", L.mesh, a);
      if (s.snapshots) write_level_snapshots(ldir, L, a, view);
      write_labels(ldir / "labels.seg", labels);
      write_labels(ldir / (remeshed ? "labels-on-remeshed.seg" : "labels-on-input.seg"), labels_on_input(seg, L));
      // Per region: faces, area, mean roughness (the mean of the first feature over its faces' vertices) and its
      // K-means class (the class most of its faces' corners are in; 0 = smoothest).
      const int R = L.merged.regions.count, K = std::max(1, L.clustering.count);
      std::vector<std::size_t> faces(R, 0), votes(std::size_t(R) * K, 0);
      std::vector<double> area(R, 0.0), rough(R, 0.0), absolute(R, 0.0);
      double total_area = 0, rough_area = 0;  // by the classes of the faces' corners, before regions form
      const auto absolute_it = std::find(L.measures.begin(), L.measures.end(), Measure::NormalRoughness);
      const std::vector<double>* absolute_values =
          absolute_it == L.measures.end() ? nullptr : &L.measure_values[absolute_it - L.measures.begin()];
      for (Index f = 0; f < L.mesh.num_faces(); ++f) {
        const int r = L.merged.regions.face_region[f];
        const double face = face_area(L.mesh, f);
        ++faces[r];
        area[r] += face;
        total_area += face;
        int rough_corners = 0;
        for (Index v : L.mesh.triangles[f]) {
          rough_corners += K > 1 && L.clustering.label[v] == K - 1;
          rough[r] += L.features.row(v)[0] / 3.0;
          if (absolute_values) absolute[r] += (*absolute_values)[v] / 3.0;
          ++votes[std::size_t(r) * K + std::clamp(L.clustering.label[v], 0, K - 1)];
        }
        if (rough_corners >= 2) rough_area += face;
      }
      nlohmann::ordered_json regions = nlohmann::ordered_json::array();
      for (int r = 0; r < R; ++r) {
        const auto first = votes.begin() + std::ptrdiff_t(r) * K;
        const int cls = static_cast<int>(std::max_element(first, first + K) - first);
        nlohmann::ordered_json region = {{"label", r},
                                         {"faces", faces[r]},
                                         {"area", area[r]},
                                         {"mean_roughness", rough[r] / faces[r]},
                                         {"class", cls},
                                         {"roughness_class", class_name(cls, K)}};
        if (absolute_values) region["absolute_roughness"] = absolute[r] / faces[r];
        regions.push_back(std::move(region));
      }
      levels.push_back({{"level", L.level},
                        {"faces", L.mesh.num_faces()},
                        {"clusters", L.clustering.count},
                        {"cluster_bic", L.cluster_choice.bic},
                        {"grown_regions", L.grown.count},
                        {"regions", R},
                        {"threshold_used", L.merged.threshold_used >= 0 ? nlohmann::ordered_json(L.merged.threshold_used)
                                                                         : nlohmann::ordered_json()},
                        // What ended the merging: the region count, the threshold, or no two regions left to join.
                        {"merging_stopped_by", L.merged.below_target > 0          ? "min_region_area"
                                               : R <= std::max(s.regions, 1)       ? "regions"
                                               : L.merged.threshold_used >= 0 ? "threshold"
                                                                              : "adjacency"},
                        {"regions_asked", s.regions},
                        // The area of the faces with at least two corners in the roughest class, over the level's.
                        {"rough_area_fraction", total_area > 0 ? rough_area / total_area : 0.0},
                        {"small_regions_merged", L.merged.small_merges},
                        {"seconds", {{"features", L.seconds_features}, {"kmeans", L.seconds_kmeans},
                                     {"growing", L.seconds_growing}, {"merging", L.seconds_merging}}},
                        {"region_list", regions}});
      if (verbose)
        std::fprintf(stderr, "rugosa: level %d: %d clusters, %d regions\n", L.level, L.clustering.count, R);
    }
    input_writer.join();
    if (input_error) std::rethrow_exception(input_error);
    summary["levels"] = levels;
    // Everything done in the output folder: region statistics, colours and every file but summary.json.
    const auto now = std::chrono::steady_clock::now();
    summary["seconds"]["write"] = std::chrono::duration<double>(now - write_start).count();
    summary["seconds"]["total"] = std::chrono::duration<double>(now - start).count();
    write_file_atomic(tmp / "summary.json", summary.dump(2) + "\n");
    if (s.report) write_report(tmp, {.up = s.up});
  });
  if (remeshed)
    fmt::print("{}: {} of its remeshing segmented into {}; the original coloured by level {} in "
               "{}/original-segmented.ply\n",
               s.mesh, count_of(seg.levels.size(), "level"), s.dir, color_level, s.dir);
  else
    fmt::print("{}: {} segmented into {}; input coloured by level {} in {}/input-segmented.ply\n", s.mesh,
               count_of(seg.levels.size(), "level"), s.dir, color_level, s.dir);
  if (s.report) fmt::print("  report: {}/report.html\n", s.dir);
  if (remeshed)
    fmt::print(
        "  remeshed ({}) in {}/remeshed.ply, coloured in remeshed-segmented.ply, labels per level in "
        "level<j>/labels-on-remeshed.seg; labels on the original's {} in {}/labels-on-original.seg\n{}",
        count_of(mesh.num_faces(), "face"), s.dir, count_of(file.mesh.num_faces(), "face"), s.dir,
        remesh_report_text(remesh_json));
  for (const auto& L : seg.levels)
    fmt::print("  level {}: {}, {}{}, {}{}\n", L.level, count_of(L.mesh.num_faces(), "face"),
               count_of(L.clustering.count, "cluster"),
               s.clusters == "auto" && L.cluster_choice.clusters == 1
                   ? fmt::format(" (nothing rough: under 1% of the vertices above --rough-above {:g})", s.rough_above)
               : o.classify == Classification::Absolute &&
                       std::find(L.clustering.label.begin(), L.clustering.label.end(), 1) == L.clustering.label.end()
                   ? fmt::format(" (nothing rough: no vertex above --rough-above {:g})", s.rough_above)
                   : "",
               count_of(L.merged.regions.count, "region"),
               L.merged.below_target > 0
                   ? fmt::format(" ({} asked: the others were under {:g}% of the area, --min-region-area)", s.regions,
                                 100 * s.min_region_area)
                   : "");
}

}  // namespace

void add_segment_command(CLI::App& app) {
  auto s = std::make_shared<SegmentSettings>();
  CLI::App* cmd = app.add_subcommand("segment", "Roughness segmentation of every level of a semi-regular mesh");
  cmd->add_option("mesh", s->mesh, "Semi-regular mesh")->required();
  cmd->add_option("-o,--output", s->dir, "Output folder")->required();
  add_overwrite_flag(cmd, s->overwrite);
  add_triangulate_flag(cmd, s->triangulate);
  cmd->add_option("--min-region-area", s->min_region_area,
                  "Regions under this fraction of the surface merge into their closest neighbour first, even below "
                  "--regions (0: none)")
      ->default_val(MergeOptions{}.min_area_fraction)
      ->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--classify", s->classify,
                  "absolute: rough where normal_roughness (normal details beyond the smooth surface, over the edge "
                  "length) is above --rough-above, the same scale on every mesh and level; kmeans: classes from "
                  "K-means on --features, relative to each mesh (the paper)")
      ->check(CLI::IsMember({"kmeans", "absolute"}))
      ->default_val("absolute");
  add_coefficient_scale_option(cmd, s->coefficient_scale);
  cmd->add_flag("--paper", s->paper,
                "The paper's pipeline: --classify kmeans --clusters 2 --features log_norm,angle_half "
                "--coefficient-scale paper --min-region-area 0, and Lavoue's D_ij for merging (flags given "
                "beside it win)");
  cmd->add_option("--rough-above", s->rough_above, "The bound of --classify absolute")
      ->default_val(SegmentOptions{}.rough_above)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--clusters", s->clusters,
                  "K of K-means (1 to 64), or auto: per level the K from 1 to 3 of least BIC of a Gaussian mixture "
                  "(1 where the features have one mode: nothing rough)")
      ->default_val("2")
      ->check([](const std::string& v) -> std::string {
        if (v == "auto") return "";
        try {
          std::size_t used = 0;
          const int k = std::stoi(v, &used);
          if (used == v.size() && k >= 1 && k <= 64) return "";
        } catch (...) {
        }
        return "--clusters is auto or a number from 1 to 64, not '" + v + "'";
      });
  cmd->add_option("--regions", s->regions, "Target number of regions after merging")->default_val(10)->check(CLI::Range(1, 1 << 30));
  cmd->add_option("--level", s->level, "Analysis level to segment (0 = base) or all")->default_val("all");
  cmd->add_option("--features", s->features, "Per-vertex features (norm log_norm angle_half angle_full kmin kmax "
                                             "curvature_deviation smoothing_difference normal_roughness; default "
                                             "log_norm,angle_half, and log_norm alone on a remeshing, whose details "
                                             "lie along the normal)")
      ->delimiter(',');
  cmd->add_option("--weights", s->weights, "One weight per feature")->delimiter(',');
  cmd->add_option("--predict", s->predict, "Prediction of the analysis")
      ->check(CLI::IsMember({"midpoint", "butterfly", "zorin", "compact"}))
      ->default_val("midpoint");
  cmd->add_option("--update", s->update, "Update of the analysis")->check(CLI::IsMember({"none", "mean", "lsq"}))->default_val("none");
  cmd->add_option("--seed", s->seed, "Seed of k-means++ and of the colours")->default_val(1);
  cmd->add_option("--threshold", s->threshold,
                  "Stop merging when the smallest D_ij exceeds this; merging stops at the threshold or at --regions, "
                  "whichever comes first")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--merge-descriptor", s->merge_descriptor,
                  "What region merging compares: roughness (the K-means features), curvature (kmin, kmax, as "
                  "Lavoue 2005) or both")
      ->check(CLI::IsMember({"roughness", "curvature", "both"}))
      ->default_val("roughness");
  cmd->add_flag("--auto-threshold", s->auto_threshold,
                "Threshold from the D_ij distribution (median + 2 MAD), instead of --threshold; merging stops at it "
                "or at --regions, whichever comes first");
  cmd->add_option("--color-level", s->color_level,
                  "Level whose segmentation colours input-segmented.ply (default J-2, or the finest level segmented "
                  "when --level leaves J-2 out)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--snapshots", s->snapshots,
                "Also write PNG pictures: level<j>/snapshot.png (regions), snapshot-classes.png, "
                "snapshot-<measure>.png, and input-segmented.png");
  cmd->add_flag("--report", s->report, "Also write report.html: 3-D viewer, maps, histograms and tables (offline)");
  cmd->add_flag("--remesh", s->remesh,
                "Segment a semi-regular remeshing (see rugosa remesh) and carry the labels back to this mesh (the "
                "original); a mesh that is already semi-regular is segmented as it is");
  cmd->add_flag("--force-remesh", s->force_remesh, "--remesh even a mesh that is already semi-regular");
  add_remesh_flags(cmd, s->remesh_flags, "remesh-");
  cmd->add_option("--remeshed", s->remeshed,
                  "Segment this earlier remeshing of the mesh (from rugosa remesh, or remeshed.ply of an earlier "
                  "segment --remesh) instead of remeshing again; the labels come back to the mesh as with --remesh")
      ->check(CLI::ExistingFile);
  add_view_options(cmd, s->up, s->view);
  cmd->callback([s, cmd] {
    s->features_given = cmd->count("--features") > 0;
    if (s->paper) {
      auto unless_given = [&](const char* flag, auto& field, auto value) {
        if (cmd->count(flag) == 0) field = value;
      };
      // The settings paper_segment_options() has; the rest of it (merging) is taken in run_segment().
      const SegmentOptions paper = paper_segment_options();
      std::vector<std::string> features;
      for (Measure m : paper.features) features.push_back(measure_name(m));
      unless_given("--classify", s->classify, std::string(classification_name(paper.classify)));
      unless_given("--clusters", s->clusters, std::to_string(paper.kmeans.clusters));
      unless_given("--coefficient-scale", s->coefficient_scale, std::string(coefficient_scale_name(paper.roughness.scale)));
      unless_given("--min-region-area", s->min_region_area, paper.merge.min_area_fraction);
      unless_given("--features", s->features, features);
      s->features_given = true;  // the paper's features, on a remeshing too
    }
    run_segment(*s);
  });
}

}  // namespace rugosa::cli
