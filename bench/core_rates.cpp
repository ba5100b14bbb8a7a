// What one core of this machine does per cycle, measured: the clock (a chain of dependent integer
// adds, one a cycle on every x86 core), and the throughput of the 512-bit instructions the bond
// loop is made of (twelve independent chains each, so no latency shows).  The yardstick that
// bench/sweep_roof.py divides the loop's instruction counts by; not a test.
//   core_rates [SECONDS]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#if defined(__x86_64__)
#define R10(x) x x x x x x x x x x
#define Z12(op)                                                                                                                    \
  op " %%zmm0,%%zmm1,%%zmm2\n" op " %%zmm0,%%zmm1,%%zmm3\n" op " %%zmm0,%%zmm1,%%zmm4\n" op " %%zmm0,%%zmm1,%%zmm5\n" op             \
     " %%zmm0,%%zmm1,%%zmm6\n" op " %%zmm0,%%zmm1,%%zmm7\n" op " %%zmm0,%%zmm1,%%zmm8\n" op " %%zmm0,%%zmm1,%%zmm9\n" op            \
     " %%zmm0,%%zmm1,%%zmm10\n" op " %%zmm0,%%zmm1,%%zmm11\n" op " %%zmm0,%%zmm1,%%zmm12\n" op " %%zmm0,%%zmm1,%%zmm13\n"
#define CLOB "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9", "xmm10", "xmm11", "xmm12", "xmm13"

template <class F> static double seconds(F &&f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int main(int argc, char **argv) {
  const double budget = argc > 1 ? std::atof(argv[1]) : 0.3; // seconds a figure, roughly
  const long n = (long)(budget * 3e8);
  long x = 0;
  const double tc = seconds([&] {
    for (long i = 0; i < n; ++i) asm volatile(R10("add $1,%0\n") : "+r"(x));
  });
  const double ghz = 10.0 * n / tc / 1e9;
  std::printf("core_rates: clock %.3f GHz (dependent adds)\n", ghz);
  asm volatile("vxorpd %%zmm0,%%zmm0,%%zmm0\n vxorpd %%zmm1,%%zmm1,%%zmm1" ::: "xmm0", "xmm1");
  const long m = n / 12;
  auto rate = [&](const char *what, double t) { std::printf("core_rates: %-34s %.2f a cycle\n", what, 120.0 * m / (t * ghz * 1e9)); };
#ifdef __AVX512F__
  rate("vfmadd231pd zmm", seconds([&] { for (long i = 0; i < m; ++i) asm volatile(R10(Z12("vfmadd231pd")) ::: CLOB); }));
  rate("vmulpd zmm", seconds([&] { for (long i = 0; i < m; ++i) asm volatile(R10(Z12("vmulpd")) ::: CLOB); }));
  rate("vaddpd zmm", seconds([&] { for (long i = 0; i < m; ++i) asm volatile(R10(Z12("vaddpd")) ::: CLOB); }));
  rate("vfmadd231ps zmm", seconds([&] { for (long i = 0; i < m; ++i) asm volatile(R10(Z12("vfmadd231ps")) ::: CLOB); }));
  rate("vfmadd231pd and vaddpd zmm, mixed", seconds([&] {
         for (long i = 0; i < m; ++i)
           asm volatile(R10("vfmadd231pd %%zmm0,%%zmm1,%%zmm2\n vaddpd %%zmm0,%%zmm1,%%zmm3\n vfmadd231pd %%zmm0,%%zmm1,%%zmm4\n"
                            "vaddpd %%zmm0,%%zmm1,%%zmm5\n vfmadd231pd %%zmm0,%%zmm1,%%zmm6\n vaddpd %%zmm0,%%zmm1,%%zmm7\n"
                            "vfmadd231pd %%zmm0,%%zmm1,%%zmm8\n vaddpd %%zmm0,%%zmm1,%%zmm9\n vfmadd231pd %%zmm0,%%zmm1,%%zmm10\n"
                            "vaddpd %%zmm0,%%zmm1,%%zmm11\n vfmadd231pd %%zmm0,%%zmm1,%%zmm12\n vaddpd %%zmm0,%%zmm1,%%zmm13\n") ::: CLOB);
       }));
  rate("vrsqrt14pd zmm", seconds([&] {
         for (long i = 0; i < m; ++i)
           asm volatile(R10("vrsqrt14pd %%zmm1,%%zmm2\n vrsqrt14pd %%zmm1,%%zmm3\n vrsqrt14pd %%zmm1,%%zmm4\n vrsqrt14pd %%zmm1,%%zmm5\n"
                            "vrsqrt14pd %%zmm1,%%zmm6\n vrsqrt14pd %%zmm1,%%zmm7\n vrsqrt14pd %%zmm1,%%zmm8\n vrsqrt14pd %%zmm1,%%zmm9\n"
                            "vrsqrt14pd %%zmm1,%%zmm10\n vrsqrt14pd %%zmm1,%%zmm11\n vrsqrt14pd %%zmm1,%%zmm12\n vrsqrt14pd %%zmm1,%%zmm13\n") ::: CLOB);
       }));
#else
  std::printf("core_rates: built without AVX-512: the clock only\n");
#endif
  std::printf("core_rates: load average %.2f\n", [] { double l[1]; return getloadavg(l, 1) == 1 ? l[0] : -1.0; }());
  return 0;
}
#else
int main() {
  std::printf("core_rates: x86-64 only\n");
  return 0;
}
#endif
