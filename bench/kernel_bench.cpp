// Bond-loop micro benchmark: the PMB force kernel alone on a box lattice, no PETSc.
//   kernel_bench NX NY NZ [M] [REPEATS] [JSON]    (defaults: the dx = 0.02 beam, 216 18 20, m = 4, 50)
// Prints pair-bond updates per second and ns per pair for the kernel as built; with JSON, also writes
// the figures there (what bench/report reads).
#include "bonds/family.hpp"
#include "bonds/sweep.hpp"
#include "physics/pmb.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

using namespace icepd;

int main(int argc, char **argv) {
  const int nx = argc > 1 ? atoi(argv[1]) : 216, ny = argc > 2 ? atoi(argv[2]) : 18, nz = argc > 3 ? atoi(argv[3]) : 20;
  const double m = argc > 4 ? atof(argv[4]) : 4.0;
  const int reps = argc > 5 ? atoi(argv[5]) : 50;
  const char *json = argc > 6 ? argv[6] : nullptr;
  const double dx = 0.02;
  std::map<std::string, double> fig; // the figures for JSON: name -> value
  std::vector<Ijk> pts;
  LatticeFrame frame;
  frame.dx = dx;
  lattice_points_in_box({{0, 0, 0}, {nx * dx, ny * dx, nz * dx}}, frame, pts);
  order_lattice_points(pts);
  const size_t n = pts.size();
  Stencil st = Stencil::make(m);
  std::vector<double> vol(n, dx * dx * dx), fam(n), brk(n);
  std::vector<uint32_t> mask(n * st.words(), 0);
  BondCSR g;
  build_bond_family(st, n, pts, vol.data(), mask.data(), g, fam.data(), brk.data());
  std::vector<double> xi(st.max_d2 + 1), ixi(st.max_d2 + 1);
  for (int k = 1; k <= st.max_d2; ++k) ixi[k] = 1 / (xi[k] = dx * std::sqrt(k));
  PMBKernelParams p;
  std::vector<double> cb(st.max_d2 + 1, pmb_micromodulus(5e9, 0.25, m * dx));
  p.cb = cb.data();
  p.s0 = 0.1;
  p.xi = xi.data();
  p.inv_xi = ixi.data();
  std::vector<double> y4(4 * n), f4(4 * n);
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) y4[4 * i + a] = (pts[i][a] + 0.5) * dx * (1 + 1e-4 * std::sin(0.1 * i + a));
    y4[4 * i + 3] = vol[i];
  }
  std::vector<BondRef> over;
  auto time_kernel = [&](auto kernel) { // best of reps, forces zeroed before each
    double best = 1e300;
    for (int r = 0; r < reps; ++r) {
      std::fill(f4.begin(), f4.end(), 0.0);
      auto t0 = std::chrono::steady_clock::now();
      kernel();
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
  };
  auto time_it = [&]() { return time_kernel([&] { pmb_bond_forces(n, g, p, y4.data(), f4.data(), &over); }); };
  const double best = time_it(), pairs = (double)g.intact();
  std::printf("kernel_bench: %zu points, %.0f pairs, best of %d: %.2f ms per evaluation, %.1f M pair-bond updates/s, %.2f ns/pair "
              "(CSR gather/scatter)\n",
              n, pairs, reps, 1e3 * best, pairs / best / 1e6, 1e9 * best / pairs);
  fig["points"] = (double)n, fig["pairs"] = pairs, fig["csr_M_per_s"] = pairs / best / 1e6;
  { // the lattice-offset sweep on the same bonds, timed in the same run, and its forces against the CSR kernel's
    std::vector<double> fref(f4);
    LatticeSweep sw;
    lattice_sweep_build(sw, st, n, n, pts, g, p, dx * dx * dx);
    const double bs = time_kernel([&] { lattice_sweep_forces(sw, n, g, y4.data(), f4.data(), &over); });
    // the kernel's work: (vector of W cells, stencil direction) iterations, and the share of their
    // lanes that are a bond (each pair is computed from both ends)
    auto iterations = [](const LatticeSweep &s) {
      double it = 0;
      for (const SweepRun &r : s.runs) it += (double)((r.c1 - r.c0 + s.W - 1) / s.W) * (r.e1 - r.e0);
      return it;
    };
    const double iters = iterations(sw);
    std::printf("kernel_bench: sweep: %.4g iterations of %d lanes, %.3f ns each; lanes that hold a bond: %.1f %%\n", iters, sw.W,
                1e9 * bs / iters, 100.0 * 2 * pairs / (sw.W * iters));
    double err = 0, scale = 0;
    for (size_t i = 0; i < 4 * n; ++i) err = std::max(err, std::fabs(f4[i] - fref[i])), scale = std::max(scale, std::fabs(fref[i]));
    std::printf("kernel_bench: sweep: best of %d: %.2f ms per evaluation, %.1f M pair-bond updates/s, %.2f ns/pair, %.2f x the "
                "CSR kernel; grid %lld cells for %zu points; max force difference %.2e of the largest\n",
                reps, 1e3 * bs, pairs / bs / 1e6, 1e9 * bs / pairs, best / bs, (long long)sw.cells, n, err / scale);
    fig["full_double_M_per_s"] = pairs / bs / 1e6, fig["full_double_force_error"] = err / scale;
    // the half sweep (each pair once, its force added to both ends), against the full sweep of its precision
    auto half_sweep = [&](bool single, double full) {
      LatticeSweep sh;
      sh.half = true;
      lattice_sweep_build(sh, st, n, n, pts, g, p, dx * dx * dx, single, &frame);
      const double bh = time_kernel([&] { lattice_sweep_forces(sh, n, g, y4.data(), f4.data(), &over); });
      double e3 = 0;
      for (size_t i = 0; i < 4 * n; ++i) e3 = std::max(e3, std::fabs(f4[i] - fref[i]));
      const double ith = iterations(sh);
      const char *prec = single ? "single" : "double";
      std::printf("kernel_bench: half sweep, %s precision: %.2f ms per evaluation, %.1f M pair-bond updates/s, %.2f x the full "
                  "%s sweep; %.4g iterations of %d lanes, %.3f ns each; max force difference %.2e of the largest\n",
                  prec, 1e3 * bh, pairs / bh / 1e6, full / bh, prec, ith, sh.W, 1e9 * bh / ith, e3 / scale);
      fig[std::string("half_") + prec + "_M_per_s"] = pairs / bh / 1e6, fig[std::string("half_") + prec + "_force_error"] = e3 / scale;
    };
    half_sweep(false, bs);
    { // single precision, same bonds
      LatticeSweep sf;
      lattice_sweep_build(sf, st, n, n, pts, g, p, dx * dx * dx, true, &frame);
      const double bf = time_kernel([&] { lattice_sweep_forces(sf, n, g, y4.data(), f4.data(), &over); });
      double e2 = 0;
      for (size_t i = 0; i < 4 * n; ++i) e2 = std::max(e2, std::fabs(f4[i] - fref[i]));
      std::printf("kernel_bench: sweep, single precision: %.2f ms per evaluation, %.1f M pair-bond updates/s, %.2f x the CSR "
                  "kernel; max force difference %.2e of the largest\n",
                  1e3 * bf, pairs / bf / 1e6, best / bf, e2 / scale);
      fig["full_single_M_per_s"] = pairs / bf / 1e6, fig["full_single_force_error"] = e2 / scale;
      const double itf = iterations(sf);
      std::printf("kernel_bench: sweep, single precision: %.4g iterations of %d lanes, %.3f ns each\n", itf, sf.W, 1e9 * bf / itf);
      half_sweep(true, bf);
    }
    const double load = [] { double l[1]; return getloadavg(l, 1) == 1 ? l[0] : -1.0; }();
    std::printf("kernel_bench: load average %.2f\n", load);
    fig["load_average"] = load;
  }
  // Broken bonds cost nothing: commit half of every row's bonds as broken and time again.
  for (size_t i = 0; i < n; ++i)
    for (uint32_t b = g.start[i] + g.count[i] / 2; b < g.start[i] + g.count[i]; ++b) over.push_back({(uint32_t)i, b});
  commit_broken_bonds(st, n, pts.data(), vol.data(), over, g, mask.data(), brk.data());
  const double half = time_it();
  std::printf("kernel_bench: with %.0f of the bonds broken: %.2f ms per evaluation (%.2f of the intact time)\n",
              pairs - (double)g.intact(), 1e3 * half, half / best);
  fig["csr_half_broken_over_intact"] = half / best;
  if (json) {
    FILE *f = std::fopen(json, "w");
    if (!f) {
      std::fprintf(stderr, "kernel_bench: cannot write %s\n", json);
      return 1;
    }
    std::fprintf(f, "{\"lattice\": [%d, %d, %d], \"horizon_factor\": %g, \"repeats\": %d", nx, ny, nz, m, reps);
    for (const auto &kv : fig) std::fprintf(f, ", \"%s\": %.9g", kv.first.c_str(), kv.second);
    std::fprintf(f, "}\n");
    std::fclose(f);
  }
  return 0;
}
