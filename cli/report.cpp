// Builds report.html from a segment output folder. Meshes travel as base64 of little-endian binary arrays (the
// layout is described at the top of report/src/viewer.js), the histograms are computed here, so that the
// page opens fast on large meshes and shows the same counts as the CSV files.

#include "report.hpp"

#include "commands.hpp"

#include "figures.hpp"
#include "report_assets.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/io.hpp>

#include <algorithm>
#include <bit>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace rugosa::cli {
namespace {

using Json = nlohmann::ordered_json;

std::string base64(std::string_view bytes) {
  static constexpr char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]),
               c = static_cast<unsigned char>(bytes[i + 2]);
    out += table[a >> 2];
    out += table[((a & 3) << 4) | (b >> 4)];
    out += table[((b & 15) << 2) | (c >> 6)];
    out += table[c & 63];
  }
  if (i < bytes.size()) {
    const auto a = static_cast<unsigned char>(bytes[i]);
    const auto b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0u;
    out += table[a >> 2];
    out += table[((a & 3) << 4) | (b >> 4)];
    out += i + 1 < bytes.size() ? table[(b & 15) << 2] : '=';
    out += '=';
  }
  return out;
}

template <typename T>
void append(std::string& out, T v) {
  static_assert(std::endian::native == std::endian::little, "the report's arrays are little endian");
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// JSON that can sit inside a <script> element: "</" cannot end it early.
std::string script_json(const Json& j) {
  std::string s = j.dump();
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<' && i + 1 < s.size() && s[i + 1] == '/') out += "<\\";
    else out += s[i];
  }
  return out;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open it: is this a `rugosa segment` output folder?");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* description_of(const std::string& measure) {
  static const std::map<std::string, const char*> d = {
      {"norm", "wavelet coefficient norm"},
      {"log_norm", "stretched log of the coefficient norm"},
      {"angle_half", "coefficient-normal angle in [0, \u03c0/2]"},
      {"angle_full", "coefficient-normal angle in [0, \u03c0]"},
      {"kmin", "minimum principal curvature"},
      {"kmax", "maximum principal curvature"},
      {"curvature_deviation", "local standard deviation of curvature"},
      {"smoothing_difference", "normal change under Laplacian smoothing"},
      {"normal_roughness", "normal detail beyond the smooth surface, over the edge length (absolute)"}};
  const auto it = d.find(measure);
  return it == d.end() ? "" : it->second;
}

struct Entry {
  Json meta;
  std::string blob;  // base64
  Vec3 front;        // of the mesh standing along the viewer's up axis (front_of())
};

// One mesh of the folder as a report entry: geometry, labels (palette from the face colours), classes, measures.
Entry make_entry(const std::filesystem::path& path, const std::string& key, Json meta, const Vec3& up) {
  const MeshFile file = read_mesh(path, {.attributes = true});
  const TriangleMesh& m = file.mesh;
  const MeshAttributes& a = file.attributes;
  const auto label_it = std::find_if(a.face_integers.begin(), a.face_integers.end(),
                                     [](const NamedIntegers& n) { return n.name == "label"; });
  if (label_it == a.face_integers.end()) throw InputError(path.string(), "", "no 'label' face property");
  const std::vector<std::int32_t>& labels = label_it->values;
  int regions = 0;
  for (std::int32_t l : labels) {
    if (l < 0 || l > 1 << 24) throw InputError(path.string(), "", fmt::format("face label {} out of range", l));
    regions = std::max(regions, l + 1);
  }
  Json palette = Json::array();
  std::vector<Rgb> colors(regions, Rgb{128, 128, 128});
  if (!a.face_colors.empty())
    for (std::size_t f = labels.size(); f-- > 0;) colors[labels[f]] = a.face_colors[f];
  for (const Rgb& c : colors) palette.push_back({c[0], c[1], c[2]});

  std::string bytes;
  bytes.reserve(12 * m.num_vertices() + 16 * m.num_faces() + 5 * m.num_vertices() * (a.vertex_scalars.size() + 1));
  for (const Vec3& p : m.positions)
    for (int c = 0; c < 3; ++c) append(bytes, static_cast<float>(p[c]));
  for (const Triangle& t : m.triangles)
    for (Index v : t) append(bytes, static_cast<std::uint32_t>(v));
  for (std::int32_t l : labels) append(bytes, static_cast<std::uint32_t>(l));
  Json measures = Json::array();
  for (const NamedScalars& s : a.vertex_scalars) {
    for (double v : s.values) append(bytes, static_cast<float>(v));
    const Histogram h = histogram(s.values, false);
    const auto [lo, hi] = std::minmax_element(s.values.begin(), s.values.end());
    measures.push_back({{"name", s.name},
                        {"description", description_of(s.name)},
                        {"min", s.values.empty() ? 0.0 : *lo},
                        {"max", s.values.empty() ? 0.0 : *hi},
                        {"histogram", h.counts}});
  }
  int classes = 0;
  const auto class_it = std::find_if(a.vertex_integers.begin(), a.vertex_integers.end(),
                                     [](const NamedIntegers& n) { return n.name == "class"; });
  if (class_it != a.vertex_integers.end()) {
    for (std::int32_t c : class_it->values) {
      if (c < 0 || c > 255) throw InputError(path.string(), "", fmt::format("vertex class {} out of range", c));
      classes = std::max(classes, c + 1);
    }
    for (std::int32_t c : class_it->values) bytes += static_cast<char>(c);
  }
  meta["vertices"] = m.num_vertices();
  meta["faces"] = m.num_faces();
  meta["palette"] = palette;
  meta["classes"] = classes;
  meta["measures"] = measures;
  meta["blob"] = "rugosa-blob-" + key;
  return {std::move(meta), base64(bytes), front_of(m, up)};
}

}  // namespace

std::filesystem::path write_report(const std::filesystem::path& dir, const ReportOptions& options) {
  static const std::vector<std::string> axes = {"+Y", "+Z", "+X", "-Y", "-Z", "-X"};
  if (std::find(axes.begin(), axes.end(), options.up) == axes.end())
    throw InvalidArgument("the up axis is one of +Y +Z +X -Y -Z -X, not '" + options.up + "'");
  if (report_script().size() < 16)
    throw Error("this rugosa was built without the report viewer: install Node.js, run scripts/setup.sh "
                "(it fetches three.js into report/node_modules) and rebuild");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(dir.string(), "", "no such folder (give the output folder of `rugosa segment`)");
  if (std::filesystem::exists(dir / "lifting.json", ec))
    throw InputError(dir.string(), "", "a `rugosa analyze` folder: the report needs the output folder of "
                                       "`rugosa segment` (rugosa segment MESH -o DIR --report)");
  if (std::filesystem::exists(dir / "level0" / "roughness.ply", ec))
    throw InputError(dir.string(), "", "a `rugosa roughness` folder: the report needs the output folder of "
                                       "`rugosa segment` (rugosa segment MESH -o DIR --report)");
  const std::filesystem::path summary_path = dir / "summary.json";
  Json summary;
  try {
    summary = Json::parse(read_text(summary_path));
  } catch (const Json::exception& e) {
    throw InputError(summary_path.string(), "", std::string("not valid JSON: ") + e.what());
  }
  if (!summary.contains("levels") || !summary["levels"].is_array() || summary["levels"].empty())
    throw InputError(summary_path.string(), "", "no 'levels': not written by `rugosa segment`");

  summary["viewer"] = {{"up", options.up}};
  const Vec3 up = up_vector(options.up);
  std::vector<Entry> entries;
  for (const Json& l : summary["levels"]) {
    if (!l.contains("level") || !l["level"].is_number_integer())
      throw InputError(summary_path.string(), "", "a level without its number");
    const int j = l["level"].get<int>();
    entries.push_back(
        make_entry(dir / fmt::format("level{}", j) / "mesh.ply", fmt::format("level{}", j),
                   {{"key", fmt::format("level{}", j)},
                    {"title", fmt::format("level {} ({})", j, count_of(l.value("faces", 0u), "face"))},
                    {"level", j}},
                   up));
  }
  // The front the snapshots take for this up axis, from the finest level (the viewer's Front button).
  const Vec3 front = entries.back().front;
  summary["viewer"]["front"] = {front.x(), front.y(), front.z()};
  // The full-resolution meshes coloured by one level: the input; or, for a --remesh run, the remeshed copy and
  // the user's original. Those over the size limit are named on the page instead.
  const int colored_by = summary.contains("parameters") ? summary["parameters"].value("color_level", -1) : -1;
  const bool remeshed = summary.contains("remesh");
  struct Coloured {
    const char* key;
    const char* file;
    std::size_t faces;
  };
  std::vector<Coloured> coloured;
  if (remeshed) {
    coloured.push_back({"remeshed", "remeshed-segmented.ply", summary.value("remeshed_faces", std::size_t{0})});
    coloured.push_back({"original", "original-segmented.ply", summary.value("original_faces", std::size_t{0})});
  } else {
    coloured.push_back({"input", "input-segmented.ply", summary.value("faces", std::size_t{0})});
  }
  Json left_out = Json::array();
  for (const Coloured& c : coloured) {
    const std::filesystem::path path = dir / c.file;
    if (!std::filesystem::exists(path, ec)) continue;
    if (c.faces > options.max_input_faces) {
      left_out.push_back({{"mesh", c.key}, {"faces", c.faces}, {"limit", options.max_input_faces}});
      continue;
    }
    entries.push_back(make_entry(
        path, c.key,
        {{"key", c.key},
         {"title", fmt::format("{} ({}), by level {}", c.key, count_of(c.faces, "face"), colored_by)},
         {"level", -1},
         {"colored_by", colored_by}},
        up));
  }
  summary["viewer"]["left_out"] = left_out;

  std::string data = "<script type=\"application/json\" id=\"rugosa-summary\">" + script_json(summary) + "</script>\n";
  Json metas = Json::array();
  for (const Entry& e : entries) metas.push_back(e.meta);
  data += "<script type=\"application/json\" id=\"rugosa-meshes\">" + script_json(metas) + "</script>\n";
  for (const Entry& e : entries)
    data += "<script type=\"application/octet-stream\" id=\"" + e.meta["blob"].get<std::string>() + "\">" + e.blob +
            "</script>\n";

  std::string title = summary.value("input", std::string("segmentation"));
  std::string escaped;
  for (char c : title) escaped += c == '<' ? std::string("&lt;") : c == '&' ? std::string("&amp;") : std::string(1, c);
  // The markers in the order the template has them, each replaced once, so that no filled text is searched.
  const std::string_view page_template = report_template();
  std::string page;
  page.reserve(page_template.size() + data.size() + report_script().size());
  std::size_t from = 0;
  for (const auto& [marker, text] : {std::pair<std::string_view, std::string_view>{"@TITLE@", escaped},
                                     {"@DATA@", data}, {"@SCRIPT@", report_script()}}) {
    const std::size_t at = page_template.find(marker, from);
    if (at == std::string_view::npos) throw Error(fmt::format("the report template has no {}", marker));
    page.append(page_template.substr(from, at - from)).append(text);
    from = at + marker.size();
  }
  page.append(page_template.substr(from));
  const std::filesystem::path out = dir / "report.html";
  write_file_atomic(out, page);
  return out;
}

}  // namespace rugosa::cli
