#include "core/parallel.hpp"

#include <cstdlib>
#include <dlfcn.h>

namespace gouge {

std::ptrdiff_t min_parallel_items() {
  static const std::ptrdiff_t value = [] {
    const char* env = std::getenv("GOUGE_MIN_PARALLEL_ITEMS");
    if (env && *env) {
      char* end = nullptr;
      const long long v = std::strtoll(env, &end, 10);
      if (end && *end == '\0' && v >= 1) return static_cast<std::ptrdiff_t>(v);
    }
    return static_cast<std::ptrdiff_t>(4096);
  }();
  return value;
}

void limit_blas_threads() {
  if (std::getenv("OPENBLAS_NUM_THREADS")) return;
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(1);
}

} // namespace gouge
