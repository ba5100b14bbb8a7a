// icepd_stl: write the meshes IcePD's tests and example scenes use, and check a user's mesh as
// icepd will (-body_N_shape mesh).  Binary STL out, in metres.
//   icepd_stl check FILE                      the checks of a closed solid; shells, triangles, volume
//   icepd_stl box FILE xlo,ylo,zlo,xhi,yhi,zhi
//   icepd_stl cone FILE cx,cy,cz RADIUS HEIGHT SEGMENTS   (apex up)
//   icepd_stl suboff FILE [AROUND STATIONS]   the SUBOFF body in its frame (bow tip at 0, z to the sail)
#include "structures/suboff.hpp"
#include "structures/mesh_shape.hpp"
#include "structures/trimesh.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace icepd;

static bool numbers(const char *s, double *out, int n) {
  for (int k = 0; k < n; ++k) {
    char *end;
    out[k] = std::strtod(s, &end);
    if (end == s) return false;
    s = end;
    if (k + 1 < n) {
      if (*s != ',') return false;
      ++s;
    }
  }
  return *s == 0;
}

static int usage() {
  std::fprintf(stderr, "usage: icepd_stl check FILE | box FILE xlo,ylo,zlo,xhi,yhi,zhi | cone FILE cx,cy,cz RADIUS HEIGHT "
                       "SEGMENTS | suboff FILE [AROUND STATIONS]\n");
  return 2;
}

static TriMesh merge(const std::vector<TriMesh> &parts) {
  TriMesh m;
  for (const TriMesh &p : parts) {
    const int base = (int)m.v.size();
    m.v.insert(m.v.end(), p.v.begin(), p.v.end());
    for (auto t : p.f) m.f.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return m;
}

int main(int argc, char **argv) {
  if (argc < 3) return usage();
  const std::string what = argv[1], file = argv[2];
  TriMesh m;
  if (what == "check") {
    std::string err = read_mesh(file, m);
    std::vector<TriMesh> shells;
    if (err.empty()) err = check_closed_solid(m, &shells);
    for (size_t k = 0; k < shells.size() && err.empty(); ++k) err = shell_self_intersection(shells[k]);
    if (!err.empty()) {
      std::fprintf(stderr, "icepd_stl: %s: %s\n", file.c_str(), err.c_str());
      return 1;
    }
    double vol = 0;
    for (const TriMesh &s : shells) vol += s.volume();
    Eigen::Vector3d lo, hi;
    m.bounds(lo, hi);
    std::printf("%s: %zu triangles, %zu vertices, %zu closed shell(s), volume %.9g (the shells' sum), bounds (%g, %g, %g) to "
                "(%g, %g, %g)\n",
                file.c_str(), m.f.size(), m.v.size(), shells.size(), vol, lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    return 0;
  }
  double a[6];
  if (what == "box" && argc == 4 && numbers(argv[3], a, 6)) m = box_mesh({a[0], a[1], a[2]}, {a[3], a[4], a[5]});
  else if (what == "cone" && argc == 7 && numbers(argv[3], a, 3) && std::atof(argv[4]) > 0 && std::atof(argv[5]) > 0 &&
           std::atoi(argv[6]) >= 3)
    m = cone_mesh({a[0], a[1], a[2]}, std::atof(argv[4]), std::atof(argv[5]), std::atoi(argv[6]));
  else if (what == "suboff" && (argc == 3 || (argc == 5 && std::atoi(argv[3]) >= 8 && std::atoi(argv[4]) >= 8)))
    m = merge(suboff_shells(argc == 5 ? std::atoi(argv[3]) : 128, argc == 5 ? std::atoi(argv[4]) : 200));
  else return usage();
  const std::string err = write_stl(file, m, "IcePD icepd_stl " + what);
  if (!err.empty()) {
    std::fprintf(stderr, "icepd_stl: %s\n", err.c_str());
    return 1;
  }
  std::printf("icepd_stl: %s: %zu triangles\n", file.c_str(), m.f.size());
  return 0;
}
