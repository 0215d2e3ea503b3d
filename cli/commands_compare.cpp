// rugosa compare: the Princeton Segmentation Benchmark's measures of a segmentation against one reference or the
// mean over several (the benchmark's human segmentations of a model).

#include "commands.hpp"

#include <rugosa/compare.hpp>
#include <rugosa/errors.hpp>
#include <rugosa/io.hpp>

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <glob.h>
#include <memory>
#include <nlohmann/json.hpp>

namespace rugosa::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormulas = R"(Measures (Chen, Golovinskiy & Funkhouser, "A Benchmark for 3D Mesh Segmentation", SIGGRAPH 2009), SEG
scored against REF over the N faces of the mesh; labels are names only (any integers):
  rand_index       RI = sum over face pairs i<j of [together in both or apart in both] / (N(N-1)/2)
  rand_index_error 1 - RI (the benchmark's "Rand Index" plots)
  hamming_missing_rate      Rm = D_H(SEG=>REF) / A: over REF's regions, each one's area outside the SEG region
                            that overlaps it most, over the total area A
  hamming_false_alarm_rate  Rf = D_H(REF=>SEG) / A: the same over SEG's regions
  hamming_distance (Rm + Rf) / 2
  gce              min(sum_f E(SEG,REF,f), sum_f E(REF,SEG,f)) / N, E(S1,S2,f) = |R1(f) \ R2(f)| / |R1(f)|, R(f) the
                   region of face f and |.| a face count (Martin et al. 2001)
  lce              sum_f min(E(SEG,REF,f), E(REF,SEG,f)) / N
  cut_discrepancy  (sum over SEG's cut vertices of the edge-path distance to REF's nearest cut vertex + the same
                   from REF to SEG) / (|C_SEG| + |C_REF|) / avgRadius; cut vertices are the ends of edges between
                   faces of different labels, avgRadius the area-weighted mean distance of face centroids to the
                   area-weighted centroid; null when either side has no cut
--area-weighted: RI, GCE and LCE weigh faces by area (pairs by area products) instead of counting them.
--reference-set: each measure's mean over the references; cut_discrepancy over those that have one.)";

struct CompareSettings {
  std::string seg, ref, reference_set, mesh;
  bool json = false, area_weighted = false, triangulate = false;
};

// The .seg files of a folder, or the files a glob pattern matches, sorted by name.
std::vector<std::string> reference_files(const std::string& pattern) {
  std::vector<std::string> files;
  std::error_code ec;
  if (fs::is_directory(pattern, ec)) {
    for (const auto& entry : fs::directory_iterator(pattern, ec))
      if (entry.is_regular_file(ec) && entry.path().extension() == ".seg") files.push_back(entry.path().string());
    if (ec) throw InputError(pattern, "", "cannot list the folder: " + ec.message());
    if (files.empty()) throw InputError(pattern, "", "the folder has no .seg file");
  } else {
    glob_t g{};
    const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
    for (std::size_t i = 0; rc == 0 && i < g.gl_pathc; ++i)
      if (fs::is_regular_file(g.gl_pathv[i], ec)) files.emplace_back(g.gl_pathv[i]);
    globfree(&g);
    if (files.empty()) throw InputError(pattern, "", "no file matches this reference set (a folder or a glob)");
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::int64_t> labels_for(const std::string& path, const MeshFile& mesh, const std::string& mesh_path) {
  std::vector<std::int64_t> labels = read_label_values(path);
  if (labels.size() != mesh.mesh.num_faces())
    throw InputError(path, "", fmt::format("{} labels for the {} faces of {}", labels.size(), mesh.mesh.num_faces(),
                                           mesh_path));
  return labels;
}

nlohmann::ordered_json to_json(const SegmentationComparison& c) {
  nlohmann::ordered_json j = {{"rand_index", c.rand_index},
                              {"rand_index_error", c.rand_index_error},
                              {"hamming_distance", c.hamming_distance},
                              {"hamming_missing_rate", c.hamming_missing_rate},
                              {"hamming_false_alarm_rate", c.hamming_false_alarm_rate},
                              {"gce", c.gce},
                              {"lce", c.lce}};
  j["cut_discrepancy"] = c.cut_discrepancy ? nlohmann::ordered_json(*c.cut_discrepancy) : nlohmann::ordered_json();
  return j;
}

void print_text(const SegmentationComparison& c, const char* no_cut_note) {
  fmt::print("rand index        {:.9f}  (1 - RI = {:.9f})\n", c.rand_index, c.rand_index_error);
  fmt::print("hamming distance  {:.9f}  (Rm {:.9f}, Rf {:.9f})\n", c.hamming_distance, c.hamming_missing_rate,
             c.hamming_false_alarm_rate);
  fmt::print("consistency error GCE {:.9f}, LCE {:.9f}\n", c.gce, c.lce);
  if (c.cut_discrepancy)
    fmt::print("cut discrepancy   {:.9f}\n", *c.cut_discrepancy);
  else
    fmt::print("cut discrepancy   none ({})\n", no_cut_note);
}

void run_compare(const CompareSettings& s) {
  if (s.ref.empty() == s.reference_set.empty())
    throw InvalidArgument("compare: give one reference, REF or --reference-set, not " +
                          std::string(s.ref.empty() ? "neither" : "both"));
  const MeshFile file = read_mesh(s.mesh, {.triangulate = s.triangulate});
  const std::vector<std::int64_t> seg = labels_for(s.seg, file, s.mesh);
  const CompareOptions options{.area_weighted = s.area_weighted};
  if (!s.ref.empty()) {
    const SegmentationComparison c = compare_segmentations(file.mesh, seg, labels_for(s.ref, file, s.mesh), options);
    if (s.json)
      fmt::print("{}\n", to_json(c).dump(2));
    else
      print_text(c, "one of the segmentations has no cut between regions");
    return;
  }
  const std::vector<std::string> refs = reference_files(s.reference_set);
  std::vector<SegmentationComparison> each;
  for (const std::string& r : refs) each.push_back(compare_segmentations(file.mesh, seg, labels_for(r, file, s.mesh), options));
  const ComparisonMean mean = mean_comparison(each);
  if (s.json) {
    nlohmann::ordered_json j = to_json(mean.mean);
    j["references"] = mean.count;
    j["cut_discrepancy_references"] = mean.cut_discrepancy_count;
    nlohmann::ordered_json per = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < refs.size(); ++i) {
      nlohmann::ordered_json one = {{"reference", refs[i]}};
      one.update(to_json(each[i]));
      per.push_back(std::move(one));
    }
    j["per_reference"] = std::move(per);
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("mean over {} references ({} with a cut discrepancy)\n", mean.count, mean.cut_discrepancy_count);
  print_text(mean.mean, "no reference has cuts on both sides");
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto s = std::make_shared<CompareSettings>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Princeton Segmentation Benchmark measures of SEG.seg against a reference REF.seg on a mesh");
  cmd->add_option("seg", s->seg, "Segmentation to score (.seg, one integer label per face)")->required();
  cmd->add_option("ref", s->ref, "Reference segmentation (.seg)");
  cmd->add_option("--reference-set", s->reference_set,
                  "Several references of the same mesh (a folder of .seg files or a glob): the mean of each measure");
  cmd->add_option("--mesh", s->mesh, "The mesh both label")->required();
  cmd->add_flag("--area-weighted", s->area_weighted, "Rand index, GCE and LCE weighted by face area");
  cmd->add_flag("--json", s->json, "Print one JSON object");
  add_triangulate_flag(cmd, s->triangulate);
  cmd->footer(kFormulas);
  cmd->callback([s] { run_compare(*s); });
}

}  // namespace rugosa::cli
