// PLY reader (Turk 1994): ASCII, binary little and big endian; x, y, z of any scalar type; faces as a list
// property `vertex_indices` (or `vertex_index`, or the face element's only integer list) with any count and index
// types, or as triangle strips (a `tristrips` element, -1 restarting a strip). Other elements and properties are
// skipped, or kept as attributes on request; an element of vertex index lists that is neither is refused when the
// file has no faces otherwise, so faces are never dropped silently. Fast paths for fixed-size vertex records and plain triangle lists.

#include "io/io_internal.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <optional>

namespace rugosa::io_detail {
namespace {

enum class PlyType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::size_t type_size(PlyType t) {
  constexpr std::size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
  return sizes[static_cast<int>(t)];
}

std::optional<PlyType> parse_type(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::Int8;
  if (s == "uchar" || s == "uint8") return PlyType::UInt8;
  if (s == "short" || s == "int16") return PlyType::Int16;
  if (s == "ushort" || s == "uint16") return PlyType::UInt16;
  if (s == "int" || s == "int32") return PlyType::Int32;
  if (s == "uint" || s == "uint32") return PlyType::UInt32;
  if (s == "float" || s == "float32") return PlyType::Float32;
  if (s == "double" || s == "float64") return PlyType::Float64;
  return std::nullopt;
}

struct Property {
  std::string name;
  PlyType type = PlyType::Float32;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  std::string location;  // where the header declares it
  bool fixed_size() const {
    for (const Property& p : props)
      if (p.is_list) return false;
    return true;
  }
  std::size_t min_record_bytes() const {
    std::size_t s = 0;
    for (const Property& p : props) s += p.is_list ? type_size(p.count_type) : type_size(p.type);
    return s;
  }
  int find(std::string_view n) const {
    for (std::size_t i = 0; i < props.size(); ++i)
      if (props[i].name == n) return static_cast<int>(i);
    return -1;
  }
};

enum class Encoding { Ascii, LittleEndian, BigEndian };

template <typename T>
T load_raw(const char* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if constexpr (sizeof(T) > 1) {
    if (swap) {
      using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                   std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
      U u = std::bit_cast<U>(v);
      if constexpr (sizeof(T) == 2) u = static_cast<U>((u >> 8) | (u << 8));
      if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
      if constexpr (sizeof(T) == 8) u = __builtin_bswap64(u);
      v = std::bit_cast<T>(u);
    }
  }
  return v;
}

double load(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::Int8: return load_raw<std::int8_t>(p, swap);
    case PlyType::UInt8: return load_raw<std::uint8_t>(p, swap);
    case PlyType::Int16: return load_raw<std::int16_t>(p, swap);
    case PlyType::UInt16: return load_raw<std::uint16_t>(p, swap);
    case PlyType::Int32: return load_raw<std::int32_t>(p, swap);
    case PlyType::UInt32: return load_raw<std::uint32_t>(p, swap);
    case PlyType::Float32: return load_raw<float>(p, swap);
    case PlyType::Float64: return load_raw<double>(p, swap);
  }
  return 0;
}

bool is_integer(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

class PlyReader {
 public:
  PlyReader(std::string_view bytes, const std::string& name, const ReadOptions& options)
      : bytes_(bytes), name_(name), cur_(bytes, name), sink_(out_.mesh, options.triangulate),
        keep_attributes_(options.attributes) {
    out_.format = MeshFormat::Ply;
  }

  MeshFile run() {
    parse_header();
    check_nothing_dropped();
    for (const Element& e : elements_) {
      if (encoding_ == Encoding::Ascii)
        read_ascii(e);
      else
        read_binary(e);
    }
    if (encoding_ == Encoding::Ascii) {
      cur_.skip_space();
      if (!cur_.at_end()) cur_.fail("unexpected content after the last element the header declares");
    }
    if (!have_vertices_) throw InputError(name_, "", "no 'vertex' element with x, y, z properties");
    if (max_index_ >= out_.mesh.positions.size() && !out_.mesh.triangles.empty())
      throw InputError(name_, location_of(max_index_at_),
                       fmt::format("face uses vertex {} but there are {} vertices", max_index_,
                                   out_.mesh.positions.size()));
    out_.polygons_split = sink_.finish(name_);
    if (keep_attributes_) collect_attributes();
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail_byte(std::size_t offset, const std::string& problem) const {
    throw InputError(name_, "byte " + std::to_string(offset), problem);
  }

  void parse_header() {
    if (!bytes_.starts_with("ply")) throw InputError(name_, "line 1", "missing the 'ply' magic line");
    cur_.skip_line();
    bool have_format = false;
    while (true) {
      if (cur_.at_end()) cur_.fail("the header has no 'end_header' line");
      cur_.skip_blanks();
      const char* at = cur_.pos();
      const std::string_view key = cur_.token();
      const std::string where = "line " + std::to_string(++header_line_ + 1);
      if (key == "end_header") {
        cur_.skip_line();
        break;
      }
      if (key == "comment" || key == "obj_info" || key.empty()) {
        cur_.skip_line();
        continue;
      }
      if (key == "format") {
        cur_.skip_blanks();
        const std::string_view f = cur_.token();
        if (f == "ascii") encoding_ = Encoding::Ascii;
        else if (f == "binary_little_endian") encoding_ = Encoding::LittleEndian;
        else if (f == "binary_big_endian") encoding_ = Encoding::BigEndian;
        else cur_.fail_at(at, fmt::format("unknown PLY format {}", quote_token(f)));
        have_format = true;
      } else if (key == "element") {
        Element e;
        cur_.skip_blanks();
        e.name = std::string(cur_.token());
        e.count = cur_.unsigned_integer("the element count");
        e.location = where;
        elements_.push_back(std::move(e));
      } else if (key == "property") {
        if (elements_.empty()) cur_.fail_at(at, "property before any element");
        Property p;
        cur_.skip_blanks();
        std::string_view t = cur_.token();
        if (t == "list") {
          p.is_list = true;
          cur_.skip_blanks();
          const std::string_view ct = cur_.token();
          const auto c = parse_type(ct);
          if (!c || !is_integer(*c)) cur_.fail_at(at, fmt::format("bad list count type {}", quote_token(ct)));
          p.count_type = *c;
          cur_.skip_blanks();
          t = cur_.token();
        }
        const auto ty = parse_type(t);
        if (!ty) cur_.fail_at(at, fmt::format("unknown property type {}", quote_token(t)));
        p.type = *ty;
        cur_.skip_blanks();
        p.name = std::string(cur_.token());
        elements_.back().props.push_back(std::move(p));
      } else {
        cur_.fail_at(at, fmt::format("unknown header keyword {}", quote_token(key)));
      }
      cur_.skip_line();
    }
    if (!have_format) throw InputError(name_, "", "the header has no 'format' line");
    body_ = cur_.pos();
  }

  // Roles of an element's properties for rugosa.
  struct Roles {
    bool is_vertex = false, is_face = false, is_strip = false;
    int x = -1, y = -1, z = -1, indices = -1;
  };
  // The property of `e` that lists vertex indices: vertex_indices, vertex_index, or the only integer list.
  static int index_list_of(const Element& e) {
    for (const char* name : {"vertex_indices", "vertex_index"})
      if (const int k = e.find(name); k >= 0 && e.props[k].is_list) return k;
    int only = -1;
    for (std::size_t k = 0; k < e.props.size(); ++k)
      if (e.props[k].is_list && is_integer(e.props[k].type)) {
        if (only >= 0) return -1;
        only = static_cast<int>(k);
      }
    return only;
  }
  // Refuses an element that may carry the faces in a form rugosa does not read, in a file without other faces.
  void check_nothing_dropped() const {
    for (const Element& e : elements_)
      if ((e.name == "face" || e.name == "tristrips") && e.count > 0) return;
    for (const Element& e : elements_) {
      if (e.name == "vertex" || e.name == "face" || e.name == "tristrips" || e.count == 0) continue;
      for (const Property& p : e.props)
        if (p.is_list && is_integer(p.type))
          throw InputError(name_, e.location,
                           fmt::format("element '{}' holds integer lists ('{}') but rugosa reads faces only from "
                                       "'face' and 'tristrips' elements: rename it 'face' if it lists each face's "
                                       "vertices",
                                       e.name, p.name));
    }
  }
  Roles roles_of(const Element& e) {
    Roles r;
    if (e.name == "vertex") {
      r.x = e.find("x"), r.y = e.find("y"), r.z = e.find("z");
      if (r.x < 0 || r.y < 0 || r.z < 0) throw InputError(name_, e.location, "vertex element without x, y, z");
      for (int k : {r.x, r.y, r.z})
        if (e.props[k].is_list) throw InputError(name_, e.location, "vertex coordinate declared as a list");
      if (have_vertices_) throw InputError(name_, e.location, "second vertex element");
      r.is_vertex = true;
      have_vertices_ = true;
      if (keep_attributes_) capture(e, vertex_, {r.x, r.y, r.z});
      const PlyType tx = e.props[r.x].type;
      out_.precision = (tx == PlyType::Float32 && e.props[r.y].type == tx && e.props[r.z].type == tx)
                           ? Precision::Float32
                           : Precision::Float64;
    } else if (e.name == "face" || e.name == "tristrips") {
      r.indices = index_list_of(e);
      if (r.indices < 0)
        throw InputError(name_, e.location, fmt::format("{} element without a 'vertex_indices' list", e.name));
      if (!is_integer(e.props[r.indices].type))
        throw InputError(name_, e.location, fmt::format("{} vertex indices of a floating-point type", e.name));
      r.is_face = e.name == "face";
      r.is_strip = !r.is_face;
      if (keep_attributes_ && r.is_face) capture(e, face_, {r.indices});
    }
    return r;
  }

  // Kept properties of one element: the values of property k in values[k] (empty when not kept).
  struct Captured {
    const Element* element = nullptr;
    std::vector<std::vector<double>> values;
  };
  void capture(const Element& e, Captured& c, std::initializer_list<int> skip) {
    c.element = &e;
    c.values.assign(e.props.size(), {});
    keep_.assign(e.props.size(), false);
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      if (e.props[k].is_list || std::find(skip.begin(), skip.end(), static_cast<int>(k)) != skip.end()) continue;
      keep_[k] = true;
      c.values[k].reserve(e.count);
    }
  }
  void keep_value(const Roles& r, std::size_t k, double v) {
    Captured* c = r.is_vertex ? &vertex_ : r.is_face ? &face_ : nullptr;
    if (c && k < keep_.size() && keep_[k]) c->values[k].push_back(v);
  }

  // v within [lo, hi], NaN as 0 (a float property can hold one; converting it to an integer is undefined).
  static double clamped(double v, double lo, double hi) {
    return v >= lo ? (v <= hi ? v : hi) : v < lo ? lo : 0.0;
  }

  void collect_attributes() {
    auto take = [](Captured& c, std::vector<Rgb>& colors, std::vector<NamedScalars>& scalars,
                   std::vector<NamedIntegers>& integers) {
      if (!c.element) return;
      const Element& e = *c.element;
      const int rgb[3] = {e.find("red"), e.find("green"), e.find("blue")};
      const bool have_rgb = rgb[0] >= 0 && rgb[1] >= 0 && rgb[2] >= 0 && !c.values[rgb[0]].empty() &&
                            !c.values[rgb[1]].empty() && !c.values[rgb[2]].empty();
      if (have_rgb) {
        colors.resize(c.values[rgb[0]].size());
        for (std::size_t i = 0; i < colors.size(); ++i)
          for (int ch = 0; ch < 3; ++ch)
            colors[i][ch] = static_cast<std::uint8_t>(clamped(c.values[rgb[ch]][i], 0.0, 255.0));
      }
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        if (c.values[k].empty() || (have_rgb && (static_cast<int>(k) == rgb[0] || static_cast<int>(k) == rgb[1] ||
                                                 static_cast<int>(k) == rgb[2])))
          continue;
        if (is_integer(e.props[k].type)) {
          NamedIntegers n{e.props[k].name, {}};
          n.values.reserve(c.values[k].size());
          for (double v : c.values[k])
            n.values.push_back(static_cast<std::int32_t>(clamped(v, -2147483648.0, 2147483647.0)));
          integers.push_back(std::move(n));
        } else {
          scalars.push_back({e.props[k].name, std::move(c.values[k])});
        }
      }
    };
    MeshAttributes& a = out_.attributes;
    take(vertex_, a.vertex_colors, a.vertex_scalars, a.vertex_integers);
    if (out_.polygons_split == 0) take(face_, a.face_colors, a.face_scalars, a.face_integers);
  }

  // Where an error at `at` is, as the user sees it.
  std::string location_of(const char* at) const {
    if (encoding_ == Encoding::Ascii) return "line " + std::to_string(cur_.line_of(at));
    return "byte " + std::to_string(at - bytes_.data());
  }

  void note_max(Index m, const char* at) {
    if (max_index_ == kNone || m > max_index_) {
      max_index_ = m;
      max_index_at_ = at;
    }
  }

  void add_face(const Index* ids, std::size_t n, const char* at) {
    for (std::size_t c = 0; c < n; ++c) note_max(ids[c], at);
    if (n == 3)
      sink_.add_triangle(ids[0], ids[1], ids[2]);
    else
      sink_.add_polygon(ids, n, location_of(at));
  }

  // Triangle strips: each index after the first two makes a triangle with the two before it, every second one
  // reversed so that all keep the strip's orientation; -1 starts a new strip; triangles with a repeated vertex
  // (joins between strips) are left out.
  void add_strip(const double* values, std::size_t n, const char* at, std::uint64_t strip) {
    std::size_t run = 0;
    Index a = 0, b = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (values[i] == -1) {
        run = 0;
        continue;
      }
      const Index c = checked_index(values[i], at, strip, "strip");
      note_max(c, at);
      if (run >= 2 && a != b && b != c && a != c) {
        if (run % 2 == 0)
          sink_.add_triangle(a, b, c);
        else
          sink_.add_triangle(b, a, c);
      }
      a = b, b = c, ++run;
    }
  }

  Index checked_index(double v, const char* at, std::uint64_t face, const char* what = "face") {
    if (!(v >= 0 && v <= 0xfffffffe))  // NaN too (an ASCII file can spell one)
      throw InputError(name_, location_of(at), fmt::format("{} {} has vertex index {}, out of range", what, face, v));
    if (v != std::floor(v))
      throw InputError(name_, location_of(at),
                       fmt::format("{} {} has vertex index {}, not an integer", what, face, v));
    return static_cast<Index>(v);
  }

  void read_binary(const Element& e) {
    const bool swap = (encoding_ == Encoding::BigEndian) != (std::endian::native == std::endian::big);
    const Roles r = roles_of(e);
    const std::size_t offset = static_cast<std::size_t>(body_ - bytes_.data());
    const std::size_t available = bytes_.size() - offset;
    check_count_fits(e.count, std::max<std::size_t>(e.min_record_bytes(), 1), available, (e.name + " records").c_str(),
                     name_, e.location);
    if (e.fixed_size()) {
      const std::size_t stride = e.min_record_bytes();
      if (r.is_vertex) {
        std::size_t off[3] = {0, 0, 0};
        PlyType ty[3] = {};
        const int which[3] = {r.x, r.y, r.z};
        for (int c = 0; c < 3; ++c) {
          for (int k = 0; k < which[c]; ++k) off[c] += type_size(e.props[k].type);
          ty[c] = e.props[which[c]].type;
        }
        auto& pos = out_.mesh.positions;
        pos.resize(e.count);
        const char* p = body_;
        const bool floats = !swap && ty[0] == PlyType::Float32 && ty[1] == ty[0] && ty[2] == ty[0];
        const bool doubles = !swap && ty[0] == PlyType::Float64 && ty[1] == ty[0] && ty[2] == ty[0];
        for (std::uint64_t i = 0; i < e.count; ++i, p += stride) {
          Vec3& v = pos[i];
          if (floats) {
            float f[3];
            for (int c = 0; c < 3; ++c) std::memcpy(&f[c], p + off[c], 4);
            v = Vec3(f[0], f[1], f[2]);
          } else if (doubles) {
            for (int c = 0; c < 3; ++c) std::memcpy(&v[c], p + off[c], 8);
          } else {
            for (int c = 0; c < 3; ++c) v[c] = load(p + off[c], ty[c], swap);
          }
          if (!v.allFinite())
            fail_byte(static_cast<std::size_t>(p - bytes_.data()), fmt::format("vertex {} has a non-finite coordinate", i));
          if (keep_attributes_)
            for (std::size_t k = 0, o = 0; k < e.props.size(); o += type_size(e.props[k].type), ++k)
              keep_value(r, k, load(p + o, e.props[k].type, swap));
        }
      }
      body_ += e.count * stride;
      return;
    }
    const char* end = bytes_.data() + bytes_.size();
    const char* p = body_;
    auto need = [&](std::size_t n, std::uint64_t i) {
      if (static_cast<std::size_t>(end - p) < n)
        fail_byte(static_cast<std::size_t>(p - bytes_.data()),
                  fmt::format("unexpected end of file in {} {} of {} (binary PLY cut short)", e.name, i, e.count));
    };
    // Fast path: faces that are one list of uchar counts and 32-bit indices.
    const bool plain_faces = r.is_face && e.props.size() == 1 && e.props[0].count_type == PlyType::UInt8 &&
                             (e.props[0].type == PlyType::Int32 || e.props[0].type == PlyType::UInt32) && !swap;
    if (r.is_face) out_.mesh.triangles.reserve(out_.mesh.triangles.size() + e.count);
    if (r.is_vertex) out_.mesh.positions.resize(e.count);  // a vertex element with a list property
    std::vector<Index> ids;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      const char* record = p;
      if (plain_faces) {
        need(1, i);
        const std::size_t n = static_cast<std::uint8_t>(*p);
        need(1 + 4 * n, i);
        if (n == 3) {
          std::int32_t t[3];
          std::memcpy(t, p + 1, 12);
          const Index a = static_cast<Index>(t[0]), b = static_cast<Index>(t[1]), c = static_cast<Index>(t[2]);
          if (e.props[0].type == PlyType::Int32 && (t[0] < 0 || t[1] < 0 || t[2] < 0))
            fail_byte(static_cast<std::size_t>(p - bytes_.data()), fmt::format("face {} has a negative vertex index", i));
          note_max(std::max({a, b, c}), p);
          sink_.add_triangle(a, b, c);
          p += 13;
          continue;
        }
      }
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& prop = e.props[k];
        if (!prop.is_list) {
          need(type_size(prop.type), i);
          if (keep_attributes_ || r.is_vertex) {
            const double v = load(p, prop.type, swap);
            if (keep_attributes_) keep_value(r, k, v);
            if (r.is_vertex) {
              const int c = static_cast<int>(k) == r.x   ? 0
                            : static_cast<int>(k) == r.y ? 1
                            : static_cast<int>(k) == r.z ? 2
                                                         : -1;
              if (c >= 0) out_.mesh.positions[i][c] = v;
            }
          }
          p += type_size(prop.type);
          continue;
        }
        const char* list_at = p;
        need(type_size(prop.count_type), i);
        const double count = load(p, prop.count_type, swap);
        p += type_size(prop.count_type);
        if (count < 0) fail_byte(static_cast<std::size_t>(list_at - bytes_.data()), "negative list length");
        const std::size_t n = static_cast<std::size_t>(count);
        need(n * type_size(prop.type), i);
        if (r.is_strip && static_cast<int>(k) == r.indices) {
          strip_values_.resize(n);
          for (std::size_t c = 0; c < n; ++c) strip_values_[c] = load(p + c * type_size(prop.type), prop.type, swap);
          add_strip(strip_values_.data(), n, list_at, i);
        } else if (r.is_face && static_cast<int>(k) == r.indices) {
          if (n != 3 && !sink_.triangulate()) fail_byte(static_cast<std::size_t>(list_at - bytes_.data()), non_triangle_message(n));
          ids.resize(n);
          for (std::size_t c = 0; c < n; ++c)
            ids[c] = checked_index(load(p + c * type_size(prop.type), prop.type, swap), list_at, i);
          add_face(ids.data(), n, list_at);
        }
        p += n * type_size(prop.type);
      }
      if (r.is_vertex && !out_.mesh.positions[i].allFinite())
        fail_byte(static_cast<std::size_t>(record - bytes_.data()),
                  fmt::format("vertex {} has a non-finite coordinate", i));
    }
    body_ = p;
  }

  void read_ascii(const Element& e) {
    const Roles r = roles_of(e);
    cur_.set_pos(body_);
    // Every value takes at least two bytes ("0 ").
    check_count_fits(e.count, 2 * std::max<std::size_t>(e.props.size(), 1), cur_.remaining(),
                     (e.name + " records").c_str(), name_, e.location);
    if (r.is_vertex) out_.mesh.positions.resize(e.count);
    if (r.is_face) out_.mesh.triangles.reserve(out_.mesh.triangles.size() + e.count);
    std::vector<Index> ids;
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& prop = e.props[k];
        cur_.skip_space();
        if (cur_.at_end())
          cur_.fail(fmt::format("unexpected end of file in {} {} of {}", e.name, i, e.count));
        if (!prop.is_list) {
          const double v = cur_.number("a number");
          if (keep_attributes_) keep_value(r, k, v);
          if (r.is_vertex) {
            if (static_cast<int>(k) == r.x) out_.mesh.positions[i].x() = v;
            if (static_cast<int>(k) == r.y) out_.mesh.positions[i].y() = v;
            if (static_cast<int>(k) == r.z) out_.mesh.positions[i].z() = v;
          }
          continue;
        }
        const char* list_at = cur_.pos();
        const std::uint64_t n = cur_.unsigned_integer("a list length");
        if (n > cur_.remaining()) cur_.fail_at(list_at, "list longer than the rest of the file");
        const bool face_list = r.is_face && static_cast<int>(k) == r.indices;
        const bool strip_list = r.is_strip && static_cast<int>(k) == r.indices;
        if (face_list && n != 3 && !sink_.triangulate()) cur_.fail_at(list_at, non_triangle_message(n));
        ids.resize(face_list ? n : 0);
        strip_values_.resize(strip_list ? n : 0);
        for (std::uint64_t c = 0; c < n; ++c) {
          cur_.skip_space();
          const double v = cur_.number("a list entry");
          if (face_list) ids[c] = checked_index(v, list_at, i);
          if (strip_list) strip_values_[c] = v;
        }
        if (face_list) add_face(ids.data(), n, list_at);
        if (strip_list) add_strip(strip_values_.data(), n, list_at, i);
      }
      if (r.is_vertex && !out_.mesh.positions[i].allFinite())
        cur_.fail(fmt::format("vertex {} has a non-finite coordinate", i));
    }
    body_ = cur_.pos();
  }

  static constexpr Index kNone = kInvalidIndex;
  std::string_view bytes_;
  const std::string& name_;
  TextCursor cur_;
  MeshFile out_;
  FaceSink sink_;
  std::vector<Element> elements_;
  Encoding encoding_ = Encoding::Ascii;
  const char* body_ = nullptr;
  std::size_t header_line_ = 0;
  bool have_vertices_ = false;
  Index max_index_ = kNone;
  const char* max_index_at_ = nullptr;
  bool keep_attributes_ = false;
  std::vector<bool> keep_;  // of the element being read
  Captured vertex_, face_;
  std::vector<double> strip_values_;  // of the strip being read
};

}  // namespace

MeshFile read_ply(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  return PlyReader(bytes, name, options).run();
}

}  // namespace rugosa::io_detail
