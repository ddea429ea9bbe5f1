// ParaView's parallel UnstructuredGrid (.pvtu): see pvtu.h.
#include "io/pvtu.h"

#include "common/error.h"
#include "io/format_support.h"
#include "io/text_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <unordered_map>

namespace evomesh {

namespace {

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string stem_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0) name.resize(dot);
  return name;
}

struct BitsHash {
  std::size_t operator()(const std::array<std::uint64_t, 3>& k) const {
    std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ull;
    h ^= (k[1] + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
    h ^= (k[2] + 0x165667B19E3779F9ull) * 0x94D049BB133111EBull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

std::array<std::uint64_t, 3> bits_of(const std::array<double, 3>& p) {
  std::array<std::uint64_t, 3> k{};
  for (int i = 0; i < 3; ++i) {
    const double x = p[static_cast<std::size_t>(i)] == 0.0 ? 0.0 : p[static_cast<std::size_t>(i)];  // -0 and 0 are one point
    std::memcpy(&k[static_cast<std::size_t>(i)], &x, sizeof x);
  }
  return k;
}

std::string point_text(const std::array<double, 3>& p) {
  std::string s = "(";
  for (int i = 0; i < 3; ++i) {
    if (i) s += ", ";
    io_detail::append_double(s, p[static_cast<std::size_t>(i)]);
  }
  return s + ")";
}

// The global ids of a piece, taken out of its point fields (empty when it has none).
std::vector<std::int64_t> take_global_ids(MeshData& piece) {
  std::vector<std::int64_t> ids;
  for (auto it = piece.point_fields.begin(); it != piece.point_fields.end(); ++it) {
    if (it->name != kGlobalNodeIds) continue;
    if (it->components != 1)
      throw InputError(piece.source, 0, std::string("the point array ") + kGlobalNodeIds + " has " + std::to_string(it->components) + " components (global ids have one)");
    ids.reserve(it->values.size());
    for (std::size_t i = 0; i < it->values.size(); ++i) {
      const double v = it->values[i];
      if (!(v == std::floor(v) && std::fabs(v) <= 9007199254740992.0))
        throw InputError(piece.source, 0, std::string("point ") + std::to_string(i) + ": " + kGlobalNodeIds + " is not a whole number");
      ids.push_back(static_cast<std::int64_t>(v));
    }
    piece.point_fields.erase(it);
    return ids;
  }
  return ids;
}

}  // namespace

std::string pvtu_piece_folder(const std::string& pvtu_path) { return folder_of(pvtu_path) + stem_of(pvtu_path); }

std::string pvtu_piece_file_name(const std::string& pvtu_path, int k) { return stem_of(pvtu_path) + "_" + std::to_string(k) + ".vtu"; }

std::string pvtu_piece_source(const std::string& pvtu_path, int k) { return stem_of(pvtu_path) + "/" + pvtu_piece_file_name(pvtu_path, k); }

void set_global_node_ids(MeshData& mesh, const std::vector<std::int64_t>& ids) {
  if (ids.size() != mesh.n_points()) throw InternalError("set_global_node_ids: one id per point");
  PointField f{kGlobalNodeIds, 1, {}};
  f.values.reserve(ids.size());
  for (std::int64_t id : ids) f.values.push_back(static_cast<double>(id));
  for (PointField& g : mesh.point_fields)
    if (g.name == kGlobalNodeIds) {
      g = std::move(f);
      return;
    }
  mesh.point_fields.push_back(std::move(f));
}

MeshData read_pvtu_file(const std::string& path, std::vector<std::string>& warnings) {
  const FileText text = read_file_text(path);
  return read_pvtu(text.view(), path, warnings);
}

MeshData read_pvtu(std::string_view text, const std::string& path, std::vector<std::string>& warnings) {
  const auto sources = io_detail::pvtu_sources(text, path);
  MeshData out;
  out.source = path;
  bool with_ids = false;
  std::unordered_map<std::int64_t, std::int32_t> by_id;
  std::unordered_map<std::array<std::uint64_t, 3>, std::int32_t, BitsHash> by_point;
  std::vector<int> point_piece;                              // the piece a merged point came from
  std::map<std::pair<std::vector<std::int32_t>, int>, std::size_t> facet_at;  // (sorted vertices, tag) -> piece that had it
  std::vector<std::size_t> differing;                        // per point field: shared vertices whose values differ
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const auto& [source, line] = sources[k];
    const std::string piece_path = !source.empty() && source[0] == '/' ? source : folder_of(path) + source;
    const std::string which = " (piece " + std::to_string(k) + " of " + path + ", line " + std::to_string(line) + ")";
    MeshData piece;
    try {
      const FileText piece_text = read_file_text(piece_path);
      piece = read_vtu(piece_text.view(), piece_path, warnings);
    } catch (const InputError& e) {
      throw InputError(e.file(), e.line(), e.problem() + which, e.reason());
    }
    piece.source = piece_path;
    const std::vector<std::int64_t> ids = take_global_ids(piece);
    const auto refuse = [&](const std::string& problem) { throw InputError(piece_path, 0, problem + which); };
    if (k == 0) {
      out.dim = piece.dim;
      with_ids = !ids.empty();
      for (const PointField& f : piece.point_fields) out.point_fields.push_back(PointField{f.name, f.components, {}, f.rule});
      for (const CellField& f : piece.cell_fields) out.cell_fields.push_back(CellField{f.name, f.components, {}, f.rule});
      differing.assign(out.point_fields.size(), 0);
    }
    if (piece.dim != out.dim)
      refuse("a mesh of dimension " + std::to_string(piece.dim) + " among pieces of dimension " + std::to_string(out.dim));
    if (with_ids != !ids.empty())
      refuse(std::string(with_ids ? "no " : "a ") + kGlobalNodeIds + " point array, unlike piece 0: the pieces cannot be merged consistently");
    // The fields of this piece in the order of the merged ones.
    const auto matching = [&](const auto& merged, const auto& own, const char* kind) {
      std::vector<const typename std::decay_t<decltype(own)>::value_type*> found;
      for (const auto& f : merged) {
        found.push_back(nullptr);
        for (const auto& g : own)
          if (g.name == f.name && g.components == f.components) found.back() = &g;
        if (!found.back()) refuse(std::string("no ") + kind + " array '" + f.name + "' of " + std::to_string(f.components) + " components, which piece 0 has");
      }
      if (own.size() != merged.size()) refuse(std::string(kind) + " arrays that piece 0 does not have");
      return found;
    };
    const std::vector<const PointField*> pf = matching(out.point_fields, piece.point_fields, "point");
    const std::vector<const CellField*> cf = matching(out.cell_fields, piece.cell_fields, "cell");
    for (const auto& [tag, name] : piece.tag_names) {
      const auto [it, fresh] = out.tag_names.emplace(tag, name);
      if (!fresh && it->second != name) refuse("tag " + std::to_string(tag) + " named '" + name + "', but '" + it->second + "' in an earlier piece");
    }

    // Points: merged by id, or by coordinates across pieces.
    std::vector<std::int32_t> local(piece.n_points());
    for (std::size_t i = 0; i < piece.n_points(); ++i) {
      const auto& p = piece.points[i];
      std::int32_t found = -1;
      if (with_ids) {
        const auto it = by_id.find(ids[i]);
        if (it != by_id.end()) {
          found = it->second;
          if (bits_of(out.points[static_cast<std::size_t>(found)]) != bits_of(p))
            refuse("point " + std::to_string(i) + " (" + kGlobalNodeIds + " " + std::to_string(ids[i]) + ") is at " + point_text(p) + ", but at " +
                   point_text(out.points[static_cast<std::size_t>(found)]) + " in piece " + std::to_string(point_piece[static_cast<std::size_t>(found)]));
        }
      } else {
        const auto it = by_point.find(bits_of(p));
        if (it != by_point.end() && point_piece[static_cast<std::size_t>(it->second)] != static_cast<int>(k)) found = it->second;
      }
      if (found >= 0) {
        for (std::size_t f = 0; f < pf.size(); ++f) {
          const auto c = static_cast<std::size_t>(pf[f]->components);
          if (!std::equal(pf[f]->values.begin() + static_cast<std::ptrdiff_t>(i * c), pf[f]->values.begin() + static_cast<std::ptrdiff_t>((i + 1) * c),
                          out.point_fields[f].values.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(found) * c)))
            ++differing[f];
        }
        local[i] = found;
        continue;
      }
      if (out.points.size() >= static_cast<std::size_t>(INT32_MAX)) refuse("more than 2^31 points in all");
      const auto index = static_cast<std::int32_t>(out.points.size());
      local[i] = index;
      out.points.push_back(p);
      point_piece.push_back(static_cast<int>(k));
      if (with_ids) by_id.emplace(ids[i], index);
      else by_point.emplace(bits_of(p), index);
      for (std::size_t f = 0; f < pf.size(); ++f) {
        const auto c = static_cast<std::size_t>(pf[f]->components);
        out.point_fields[f].values.insert(out.point_fields[f].values.end(), pf[f]->values.begin() + static_cast<std::ptrdiff_t>(i * c),
                                          pf[f]->values.begin() + static_cast<std::ptrdiff_t>((i + 1) * c));
      }
    }

    // Elements appended; facets kept once.
    for (std::int32_t v : piece.elements) out.elements.push_back(local[static_cast<std::size_t>(v)]);
    for (std::size_t e = 0; e < piece.n_elements(); ++e) out.element_tags.push_back(piece.element_tags.empty() ? 0 : piece.element_tags[e]);
    for (std::size_t f = 0; f < cf.size(); ++f) out.cell_fields[f].values.insert(out.cell_fields[f].values.end(), cf[f]->values.begin(), cf[f]->values.end());
    const auto nf = static_cast<std::size_t>(piece.dim);
    for (std::size_t f = 0; f < piece.n_facets(); ++f) {
      std::vector<std::int32_t> key(nf);
      for (std::size_t j = 0; j < nf; ++j) key[j] = local[static_cast<std::size_t>(piece.facets[f * nf + j])];
      const std::vector<std::int32_t> vertices = key;
      std::sort(key.begin(), key.end());
      const int tag = piece.facet_tags.empty() ? 0 : piece.facet_tags[f];
      const auto [it, fresh] = facet_at.emplace(std::make_pair(std::move(key), tag), k);
      if (!fresh && it->second != k) continue;  // (a piece's own repeated facets stay as it has them)
      out.facets.insert(out.facets.end(), vertices.begin(), vertices.end());
      out.facet_tags.push_back(tag);
    }
  }
  for (std::size_t f = 0; f < differing.size(); ++f)
    if (differing[f] > 0)
      warnings.push_back(path + ": the point array '" + out.point_fields[f].name + "' differs between pieces at " + std::to_string(differing[f]) +
                         " shared vertices (the first piece's values are kept)");
  return out;
}

void write_pvtu_staged(const std::string& index_file, const std::string& piece_folder, const std::string& path, const MeshData& mesh,
                       const VtuWriteOptions& options) {
  MeshData piece = mesh;
  std::vector<std::int64_t> ids(mesh.n_points());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int64_t>(i);
  set_global_node_ids(piece, ids);
  write_vtu(piece_folder + "/" + pvtu_piece_file_name(path, 0), piece, options);
  io_detail::write_file_atomically(index_file, pvtu_text(piece, {pvtu_piece_source(path, 0)}));
}

void write_pvtu(const std::string& path, const MeshData& mesh, const VtuWriteOptions& options) {
  const std::string folder = pvtu_piece_folder(path);
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError(folder, 0, "cannot create the folder of the pieces: " + ec.message());
  write_pvtu_staged(path, folder, path, mesh, options);
}

}  // namespace evomesh
