// The Cortex-M4F check: runs every scenario of scenarios.h in float on the
// target, compares each value with the double result computed on the build
// host (expected.h: expect_gen.cc writes the values) and exits non-zero through
// semihosting on any mismatch. It also counts heap allocations around each
// scenario: the core must not allocate (linked with --wrap=_malloc_r).
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>

#include "expected.h"
#include "scenarios.h"

struct _reent;

namespace {
int heap_allocations = 0;
}  // namespace

// newlib's malloc, calloc and realloc, and so operator new, take fresh heap
// memory through _malloc_r: counting it counts the core's allocations.
extern "C" {
void* __real__malloc_r(_reent* r, std::size_t n);
void* __wrap__malloc_r(_reent* r, std::size_t n) {
  ++heap_allocations;
  return __real__malloc_r(r, n);
}
}

namespace cdra::cortex_m4 {
namespace {

// Compares one scenario's float outputs with the host's; prints one line.
bool Check(const Scenario<float>& s, const Expected& e) {
  if (std::strcmp(s.name, e.name) != 0) {
    std::printf("FAIL %s: the host computed '%s' here (stale expected.cc?)\n",
                s.name, e.name);
    return false;
  }
  Outputs<float> out;
  const int before = heap_allocations;
  s.run(out);
  const int allocations = heap_allocations - before;
  if (allocations != 0) {
    std::printf("FAIL %s: %d heap allocations\n", s.name, allocations);
    return false;
  }
  if (out.overflow || out.count != e.count) {
    std::printf("FAIL %s: %d values, host computed %d\n", s.name, out.count,
                e.count);
    return false;
  }
  float worst = 0.0f;
  bool ok = true;
  for (int i = 0; i < out.count; ++i) {
    const float error = std::fabs(out.value[i] - e.value[i]);
    const float allowed = s.atol + s.rtol * std::fabs(e.value[i]);
    if (!(error <= allowed)) {
      std::printf("FAIL %s: value %d is %.9g, host (double) %.9g\n", s.name, i,
                  static_cast<double>(out.value[i]),
                  static_cast<double>(e.value[i]));
      ok = false;
    }
    if (error > worst) worst = error;
  }
  if (ok) {
    std::printf("ok   %-32s %2d values, max |float - double| %.2e\n", s.name,
                out.count, static_cast<double>(worst));
  }
  return ok;
}

}  // namespace
}  // namespace cdra::cortex_m4

int main() {
  using cdra::cortex_m4::kExpected;
  using cdra::cortex_m4::kScenarioCount;
  using cdra::cortex_m4::kScenarios;
  if (kScenarioCount<float> != cdra::cortex_m4::kExpectedCount) {
    std::printf("FAIL %d scenarios but %d expected (stale expected.cc?)\n",
                kScenarioCount<float>, cdra::cortex_m4::kExpectedCount);
    return 1;
  }
  int failures = 0;
  for (int k = 0; k < kScenarioCount<float>; ++k) {
    failures += !cdra::cortex_m4::Check(kScenarios<float>[k], kExpected[k]);
  }
  std::printf(
      "cortex-m4f: %d of %d scenarios match the host's double results\n",
      kScenarioCount<float> - failures, kScenarioCount<float>);
  return failures == 0 ? 0 : 1;
}
