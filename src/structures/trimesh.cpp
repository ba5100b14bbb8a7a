#include "structures/trimesh.hpp"

#include <cerrno>
#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace icepd {

using V3 = Eigen::Vector3d;

static std::string fmt_point(const V3 &p) {
  char b[96];
  std::snprintf(b, sizeof(b), "(%.6g, %.6g, %.6g)", p[0], p[1], p[2]);
  return b;
}

double TriMesh::volume() const {
  double s = 0; // sum of signed tetrahedra (origin, a, b, c)
  for (const auto &t : f) s += v[t[0]].dot(v[t[1]].cross(v[t[2]]));
  return s / 6;
}

void TriMesh::bounds(V3 &lo, V3 &hi) const {
  lo = V3::Constant(HUGE_VAL), hi = V3::Constant(-HUGE_VAL);
  for (const V3 &p : v) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
}

// One vertex per distinct coordinate triple (bitwise equal doubles).
struct Welder {
  struct Key {
    double x, y, z;
    bool operator==(const Key &o) const { return std::memcmp(this, &o, sizeof(Key)) == 0; }
  };
  struct Hash {
    size_t operator()(const Key &k) const {
      uint64_t h[3];
      std::memcpy(h, &k, sizeof(h));
      return (size_t)(h[0] * 0x9E3779B97F4A7C15ull ^ (h[1] + 0x632BE59BD9B4E019ull) * 31 ^ h[2] * 0xC2B2AE3D27D4EB4Full);
    }
  };
  std::unordered_map<Key, int, Hash> map;
  TriMesh *m;
  int add(double x, double y, double z) {
    if (x == 0) x = 0; // -0 and +0 are one coordinate
    if (y == 0) y = 0;
    if (z == 0) z = 0;
    const auto it = map.emplace(Key{x, y, z}, (int)m->v.size());
    if (it.second) m->v.push_back(V3(x, y, z));
    return it.first->second;
  }
};

static std::string read_stl(const std::string &path, TriMesh &m) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open the file";
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Welder w{{}, &m};
  if (data.size() >= 84) { // binary: 80-byte header, a count, 50 bytes a triangle
    uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + 50 * (size_t)n) {
      for (uint32_t t = 0; t < n; ++t) {
        float c[9];
        std::memcpy(c, data.data() + 84 + 50 * (size_t)t + 12, sizeof(c)); // after the facet normal
        for (float x : c)
          if (!std::isfinite(x)) return "binary STL triangle " + std::to_string(t + 1) + " has a coordinate that is not a number";
        m.f.push_back({w.add(c[0], c[1], c[2]), w.add(c[3], c[4], c[5]), w.add(c[6], c[7], c[8])});
      }
      return "";
    }
  }
  // ASCII: facet normal ..., outer loop, three vertex lines, endloop, endfacet
  std::istringstream s(data);
  std::string word;
  s >> word;
  if (word != "solid")
    return "neither binary STL (" + std::to_string(data.size()) + " bytes does not match the triangle count in its header) nor ASCII STL (it does not start with 'solid')";
  int corner = 0, tri[3], line_tri = 0;
  while (s >> word) {
    if (word != "vertex") continue;
    double x, y, z;
    if (!(s >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      return "ASCII STL triangle " + std::to_string(line_tri + 1) + ": a vertex line without three numbers";
    tri[corner++] = w.add(x, y, z);
    if (corner == 3) {
      m.f.push_back({tri[0], tri[1], tri[2]});
      corner = 0;
      ++line_tri;
    }
  }
  if (corner) return "ASCII STL ends inside a triangle (" + std::to_string(corner) + " of its 3 vertices)";
  return "";
}

static std::string read_obj(const std::string &path, TriMesh &m) {
  std::ifstream in(path);
  if (!in) return "cannot open the file";
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag)) continue;
    if (tag == "v") {
      double x, y, z;
      if (!(s >> x >> y >> z)) return "line " + std::to_string(lineno) + ": 'v' needs three numbers";
      m.v.push_back(V3(x, y, z));
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string tok;
      while (s >> tok) {
        // "k", "k/t", "k/t/n", "k//n": the vertex is the first number, read whole (no wrap past 32 bits)
        errno = 0;
        char *end = nullptr;
        const long long k = std::strtoll(tok.c_str(), &end, 10);
        if (end == tok.c_str() || (*end && *end != '/') || errno == ERANGE || k == 0)
          return "line " + std::to_string(lineno) + ": face index '" + tok + "' is not a vertex number";
        const long long i = k > 0 ? k - 1 : (long long)m.v.size() + k; // negative: counted back from the last vertex
        if (i < 0 || i >= (long long)m.v.size())
          return "line " + std::to_string(lineno) + ": face index " + std::to_string(k) + " names no vertex (" +
                 std::to_string(m.v.size()) + " so far)";
        idx.push_back((int)i);
      }
      if (idx.size() < 3) return "line " + std::to_string(lineno) + ": a face needs at least 3 vertices";
      for (size_t k = 1; k + 1 < idx.size(); ++k) m.f.push_back({idx[0], idx[k], idx[k + 1]}); // a fan
    }
  }
  return "";
}

std::string read_mesh(const std::string &path, TriMesh &m) {
  m = TriMesh();
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  std::string err;
  if (ext == ".stl") err = read_stl(path, m);
  else if (ext == ".obj") err = read_obj(path, m);
  else return "unknown mesh format: the file name must end in .stl or .obj";
  if (err.empty() && m.f.empty()) err = "the file holds no triangle";
  return err;
}

std::string write_stl(const std::string &path, const TriMesh &m, const std::string &title) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return "cannot write " + path;
  char head[80] = {0};
  std::strncpy(head, title.c_str(), 79);
  out.write(head, 80);
  const uint32_t n = (uint32_t)m.f.size();
  out.write((const char *)&n, 4);
  for (const auto &t : m.f) {
    const V3 nn = (m.v[t[1]] - m.v[t[0]]).cross(m.v[t[2]] - m.v[t[0]]).normalized();
    float rec[12];
    for (int a = 0; a < 3; ++a) {
      rec[a] = (float)nn[a];
      for (int k = 0; k < 3; ++k) rec[3 + 3 * k + a] = (float)m.v[t[k]][a];
    }
    const uint16_t attr = 0;
    out.write((const char *)rec, sizeof(rec));
    out.write((const char *)&attr, 2);
  }
  return out ? "" : "cannot write " + path;
}

std::string check_closed_solid(const TriMesh &m, std::vector<TriMesh> *parts) {
  const size_t nf = m.f.size();
  V3 lo, hi;
  m.bounds(lo, hi);
  const double diag2 = (hi - lo).squaredNorm();
  auto where = [&](size_t t) {
    const auto &f = m.f[t];
    return "triangle " + std::to_string(t + 1) + " " + fmt_point(m.v[f[0]]) + " " + fmt_point(m.v[f[1]]) + " " +
           fmt_point(m.v[f[2]]);
  };
  for (size_t t = 0; t < nf; ++t) {
    const auto &f = m.f[t];
    const double area = 0.5 * (m.v[f[1]] - m.v[f[0]]).cross(m.v[f[2]] - m.v[f[0]]).norm();
    if (!(area > 1e-12 * diag2))
      return "degenerate: " + where(t) + " has area " + std::to_string(area) + " (below 1e-12 of the bounding box's diagonal squared)";
  }
  // every undirected edge: the triangles that use it, and in which direction
  std::map<std::pair<int, int>, std::vector<std::pair<size_t, bool>>> edges;
  for (size_t t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = m.f[t][k], b = m.f[t][(k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back({t, a < b});
    }
  std::vector<size_t> root(nf);
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](size_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  for (const auto &e : edges) {
    const auto &use = e.second;
    const std::string seg = "the edge " + fmt_point(m.v[e.first.first]) + " - " + fmt_point(m.v[e.first.second]);
    if (use.size() == 1) return "not closed: " + seg + " belongs to " + where(use[0].first) + " only (a hole in the surface)";
    if (use.size() > 2)
      return "not a surface: " + seg + " is shared by " + std::to_string(use.size()) + " triangles, the first " + where(use[0].first);
    if (use[0].second == use[1].second)
      return "inconsistently oriented: " + where(use[0].first) + " and " + where(use[1].first) + " run along " + seg +
             " in the same direction (one of them is flipped)";
    root[find(use[0].first)] = find(use[1].first);
  }
  // the shells
  std::map<size_t, size_t> shell_of;
  std::vector<TriMesh> out;
  std::vector<std::unordered_map<int, int>> renum;
  std::vector<size_t> first_tri;
  for (size_t t = 0; t < nf; ++t) {
    const size_t r = find(t);
    auto it = shell_of.find(r);
    if (it == shell_of.end()) {
      it = shell_of.emplace(r, out.size()).first;
      out.emplace_back();
      renum.emplace_back();
      first_tri.push_back(t);
    }
    TriMesh &s = out[it->second];
    auto &map = renum[it->second];
    std::array<int, 3> g;
    for (int k = 0; k < 3; ++k) {
      const auto ins = map.emplace(m.f[t][k], (int)s.v.size());
      if (ins.second) s.v.push_back(m.v[m.f[t][k]]);
      g[k] = ins.first->second;
    }
    s.f.push_back(g);
  }
  for (size_t k = 0; k < out.size(); ++k) {
    const double vol = out[k].volume();
    if (!(vol > 0))
      return "inside out: the closed shell with " + where(first_tri[k]) + " encloses a negative volume (" + std::to_string(vol) +
             " in the file's units cubed): its triangles face inwards; reverse their vertex order";
  }
  if (parts) *parts = std::move(out);
  return "";
}

TriMesh box_mesh(const V3 &lo, const V3 &hi) {
  TriMesh m;
  for (int c = 0; c < 8; ++c) m.v.push_back(V3((c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2]));
  // each face as two triangles, counter-clockwise seen from outside
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto &f : q) {
    m.f.push_back({f[0], f[1], f[2]});
    m.f.push_back({f[0], f[2], f[3]});
  }
  return m;
}

TriMesh cone_mesh(const V3 &c, double r, double h, int n) {
  TriMesh m;
  m.v.push_back(c);                 // base centre
  m.v.push_back(c + V3(0, 0, h));   // apex
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    m.v.push_back(c + V3(r * std::cos(a), r * std::sin(a), 0));
  }
  for (int k = 0; k < n; ++k) {
    const int a = 2 + k, b = 2 + (k + 1) % n;
    m.f.push_back({a, b, 1}); // the side, out and up
    m.f.push_back({b, a, 0}); // the base, facing down
  }
  return m;
}

} // namespace icepd
