// Distance queries per second: the analytic SUBOFF against the same body as a triangle mesh
// (CGAL's AABB tree, one per closed shell), on points within 1 cm of the surface, the band where
// contact asks.  Prints the load average beside each figure (the machine is shared).
//   mesh_bench [QUERIES]
#include "structures/mesh_shape.hpp"
#include "structures/suboff.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

using namespace icepd;

static double loadavg() {
  double l = -1;
  if (FILE *f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1;
    std::fclose(f);
  }
  return l;
}

int main(int argc, char **argv) {
  const int nq = argc > 1 ? std::atoi(argv[1]) : 200000;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  Suboff S(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 0, 1), 0.005);
  std::vector<Vec3> pts;
  while ((int)pts.size() < nq) { // a point near the hull or the sail, kept if within 1 cm outside
    const double x = 4.3 * U(rng), th = 2 * M_PI * U(rng), r = 0.5 * U(rng);
    const Vec3 p(x, r * std::cos(th), r * std::sin(th) + (U(rng) < 0.3 ? 0.25 : 0.0));
    Vec3 n;
    bool ex;
    const double d = S.body_sdf(p, &n, &ex);
    if (d >= 0 && d < 0.01) pts.push_back(p);
  }
  auto time = [&](auto &&f) {
    double sum = 0;
    const auto t0 = std::chrono::steady_clock::now();
    Vec3 n;
    for (const Vec3 &p : pts) sum += f(p, &n);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::make_pair(nq / s, sum);
  };
  const auto an = time([&](const Vec3 &p, Vec3 *n) { return S.sdf(p, n); });
  std::printf("analytic SUBOFF: %.3g queries/s (load average %.2f)\n", an.first, loadavg());
  for (auto res : {std::make_pair(128, 200), std::make_pair(176, 280), std::make_pair(256, 380)}) {
    const auto t0 = std::chrono::steady_clock::now();
    Union body; // as a structure holds its shells (StructureSet::build)
    size_t nt = 0;
    for (const TriMesh &m : suboff_shells(res.first, res.second)) body.add(std::make_unique<MeshShape>(m)), nt += m.f.size();
    const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto me = time([&](const Vec3 &p, Vec3 *n) { return body.sdf(p, n); });
    std::printf("mesh SUBOFF, %d around, %d stations: %zu triangles, trees built in %.2f s, %.3g queries/s, %.2f of the analytic "
                "(load average %.2f)\n",
                res.first, res.second, nt, build, me.first, me.first / an.first, loadavg());
  }
  return 0;
}
