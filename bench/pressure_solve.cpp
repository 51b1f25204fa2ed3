// bench-pressure_solve [checkpoint.h5] [repeats]: the pressure solve's two
// substitutions alone, on a checkpoint's pore network (or a generated dense
// packing of 12,000 spheres), with 1 and 2 threads: the double-precision
// substitution and the single-precision one (the mixed solve's correction),
// each the fastest and the median of `repeats` calls, with the factor's size
// and the memory it streams per call, and the machine's streaming read rate. The machine's noise (a
// VM) moves single calls by 20%; the fastest of many is the figure to compare.
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "dem/time_step.hpp"
#include "pfv/pore_network_builder.hpp"
#include "pfv/pressure_solver.hpp"

#include "bench_scene.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <omp.h>
#include <string>

using namespace gouge;

namespace {

template <typename F>
std::pair<double, double> time_calls(int repeats, F&& f) {
  std::vector<double> t(repeats);
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t[r] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  std::sort(t.begin(), t.end());
  return {t.front(), t[t.size() / 2]};
}

} // namespace

int main(int argc, char** argv) {
  gouge::limit_blas_threads(); // as every stage does: the shell's setting changes no figure
  const Scene scene =
      testing::checkpoint_or_dense_packing(argc > 1 ? argv[1] : nullptr, "bench-pressure_solve");
  const int repeats = argc > 2 ? std::stoi(argv[2]) : 40;
  const pfv::PoreNetwork net = pfv::build_pore_network(pfv::mesh_frame_of(scene), {});
  // The paper's step (f = 0.5, E = 1 GPa) and water.
  const double dt = 0.5 * critical_time_step(scene.particles, 1e9), bulk_modulus = 2.2e9;
  std::vector<double> storage(net.cell_count());
  for (std::size_t c = 0; c < storage.size(); ++c)
    storage[c] = net.fluid_volume[c] / (bulk_modulus * dt);
  // The double factorization (CHOLMOD) and the single one (single_cholesky.hpp) on the
  // same analysis, alternated, three times each after the first (which includes the
  // analysis): the median of each.
  pfv::PressureSolver solver, single;
  solver.set_precision({true});
  pfv::SolvePrecision single_precision{true};
  single_precision.single_factorization = true;
  single.set_precision(single_precision);
  double assembly = 0, analysis = 0, factorization = 0;
  solver.prepare(net, storage, {true, false}, -1, &assembly, &analysis, &factorization);
  double ignored = 0, first_single = 0;
  single.prepare(net, storage, {true, false}, -1, &ignored, &ignored, &first_single);
  std::vector<double> double_seconds, single_seconds;
  for (int r = 0; r < 3; ++r) {
    double d = 0, s = 0;
    solver.prepare(net, storage, {true, false}, -1, nullptr, nullptr, &d);
    single.prepare(net, storage, {true, false}, -1, nullptr, nullptr, &s);
    double_seconds.push_back(d);
    single_seconds.push_back(s);
  }
  std::sort(double_seconds.begin(), double_seconds.end());
  std::sort(single_seconds.begin(), single_seconds.end());
  pfv::CholeskyFactor& f = solver.factor();
  const auto n = static_cast<std::size_t>(f.size());
  Random rng(3);
  std::vector<double> b(n), x(n);
  for (double& v : b)
    v = rng.uniform(-1, 1);
  // CHOLMOD stores each diagonal block's upper triangle too; the sweeps read the rest
  // (and the single-precision copy holds only that).
  const double values = f.factor_nonzeros(), read = f.substitution().values_read();
  std::printf("%zu unknowns, factor %.3g values stored, %.3g read per sweep (%.0f MB double, "
              "%.0f MB single) in %zu supernodes, %.0f%% in the top separators (%zu split "
              "over two threads); "
              "analysis %.3f s, factorization %.3f s\n",
              n, values, read, read * 8 / 1e6, read * 4 / 1e6, f.substitution().supernodes(),
              100 * f.substitution().top_share(), f.substitution().top_split_supernodes(),
              analysis, factorization);
  std::printf("factorization (median of 3, %d threads): double %.3f s, single %.3f s "
              "(%lld double fallbacks)\n",
              omp_get_max_threads(), double_seconds[1], single_seconds[1],
              static_cast<long long>(single.factorization_fallbacks()));
  // The float factor's solve against the double one (the mixed solve's correction).
  {
    std::vector<double> xs(n);
    f.solve(b.data(), x.data());
    single.factor().solve_single(b.data(), xs.data());
    double d = 0, scale = 0;
    for (std::size_t k = 0; k < n; ++k) {
      d = std::max(d, std::abs(xs[k] - x[k]));
      scale = std::max(scale, std::abs(x[k]));
    }
    std::printf("float factor's solve: max relative difference %.3g from the double one\n",
                d / scale);
  }
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    const auto d = time_calls(repeats, [&] { f.solve(b.data(), x.data()); });
    const auto s = time_calls(repeats, [&] { f.solve_single(b.data(), x.data()); });
    // Each substitution reads the factor twice (forward and backward sweep).
    std::printf("threads %d: double %.3f ms (median %.3f, %.1f GB/s), single %.3f ms (median "
                "%.3f, %.1f GB/s)\n",
                threads, 1e3 * d.first, 1e3 * d.second, 2 * read * 8 / d.first / 1e9, 1e3 * s.first,
                1e3 * s.second, 2 * read * 4 / s.first / 1e9);
  }
  // What the memory gives: a streaming read of 256 MB (Eigen's vectorized sum, one
  // half per thread), the rate the substitutions would reach if bandwidth bound them.
  std::vector<float> big(std::size_t(64) << 20, 1.0f);
  double sink = 0;
  for (int threads : {1, 2}) {
    const auto t = time_calls(5, [&] {
      double sum = 0;
      const std::size_t part = big.size() / threads;
#pragma omp parallel for num_threads(threads) reduction(+ : sum)
      for (int p = 0; p < threads; ++p)
        sum += Eigen::Map<const Eigen::VectorXf>(big.data() + p * part, Eigen::Index(part)).sum();
      sink += sum;
    });
    std::printf("streaming read, %d thread%s: %.1f GB/s\n", threads, threads > 1 ? "s" : "",
                big.size() * 4 / t.first / 1e9);
  }
  return sink > 0 ? 0 : 1;
}
