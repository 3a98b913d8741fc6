// Times the core's arm IK (optimising theta_os2), module FK and
// tension-closure check, in C++ alone, on the inputs bench/run.py writes, so
// that the Python API's figures have their C++-only counterpart beside them.
//
// Input lines (whitespace separated, mm and rad):
//   ik <4x4 tool pose, row-major>
//   fk <module index> <m cable lengths>
//   closure <n> <m> <n x m structure matrix, row-major>
// Output: one JSON object per operation on stdout,
//   {"name": ..., "cpp_s": seconds per call (median of the repeats),
//    "count": inputs, "positive": how many are feasible / fit / closed}
// so run.py can check that C++ and Python agree on the answers.
// Usage: cdra_bench INPUT_FILE [REPEATS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "cdra/core/arm_geometry.h"
#include "cdra/core/arm_ik.h"
#include "cdra/core/module_fk.h"
#include "cdra/core/tension_closure.h"
#include "cdra/generated/prototype_arm.h"

namespace cdra::bench {
namespace {

using core::CableVector;
using core::Mat3;
using core::RigidTransform;
using core::StructureMatrix;

// An FK "fits" its lengths when its residual over all cables is below this.
constexpr double kFitMm = 1e-6;

struct FkInput {
  int module;
  CableVector<double> lengths;
};

struct Inputs {
  std::vector<RigidTransform<double>> ik;
  std::vector<FkInput> fk;
  std::vector<StructureMatrix<double>> closure;
};

bool ReadInputs(const char* path, Inputs* in) {
  std::ifstream f(path);
  std::string kind;
  while (f >> kind) {
    if (kind == "ik") {
      RigidTransform<double> x;
      double m[16];
      for (double& v : m) f >> v;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) x.R(i, j) = m[4 * i + j];
        x.p(i) = m[4 * i + 3];
      }
      in->ik.push_back(x);
    } else if (kind == "fk") {
      FkInput x;
      int m = 0;
      f >> x.module >> m;
      if (m < 1 || m > core::kMaxCables) return false;
      x.lengths.resize(m);
      for (int i = 0; i < m; ++i) f >> x.lengths(i);
      in->fk.push_back(x);
    } else if (kind == "closure") {
      int n = 0;
      int m = 0;
      f >> n >> m;
      if (n < 1 || n > 3 || m < 1 || m > core::kMaxCables) return false;
      StructureMatrix<double> a(n, m);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < m; ++j) f >> a(i, j);
      }
      in->closure.push_back(a);
    } else {
      return false;
    }
    if (!f) return false;
  }
  return f.eof();
}

// Seconds per call: the median over `repeats` passes of (pass time / calls).
// `pass` returns how many calls gave a positive result.
template <typename Pass>
double TimePerCall(int calls, int repeats, const Pass& pass, int* positive) {
  std::vector<double> per_call;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    *positive = pass();
    const auto t1 = std::chrono::steady_clock::now();
    per_call.push_back(std::chrono::duration<double>(t1 - t0).count() / calls);
  }
  std::sort(per_call.begin(), per_call.end());
  return per_call[per_call.size() / 2];
}

void Report(const char* name, double seconds, int count, int positive) {
  std::printf(
      "{\"name\": \"%s\", \"cpp_s\": %.6e, \"count\": %d, \"positive\": %d}\n",
      name, seconds, count, positive);
}

int Run(const Inputs& in, int repeats) {
  const core::ArmGeometry<double> arm = generated::PrototypeArm<double>();
  int positive = 0;
  if (!in.ik.empty()) {
    const double s = TimePerCall(
        static_cast<int>(in.ik.size()), repeats,
        [&] {
          int feasible = 0;
          for (const RigidTransform<double>& x : in.ik) {
            feasible += core::SolveArmIk(arm, x).feasible;
          }
          return feasible;
        },
        &positive);
    Report("arm_ik", s, static_cast<int>(in.ik.size()), positive);
  }
  if (!in.fk.empty()) {
    const Mat3<double> home = Mat3<double>::Identity();
    const double s = TimePerCall(
        static_cast<int>(in.fk.size()), repeats,
        [&] {
          int fits = 0;
          for (const FkInput& x : in.fk) {
            const core::ModuleFkResult<double> r =
                core::SolveModuleFk(arm.module[x.module], x.lengths, home);
            fits += r.status == core::FkStatus::kOk && r.residual < kFitMm;
          }
          return fits;
        },
        &positive);
    Report("module_fk", s, static_cast<int>(in.fk.size()), positive);
  }
  if (!in.closure.empty()) {
    const double s = TimePerCall(
        static_cast<int>(in.closure.size()), repeats,
        [&] {
          int closed = 0;
          for (const StructureMatrix<double>& a : in.closure) {
            closed += core::IsTensionClosed(a);
          }
          return closed;
        },
        &positive);
    Report("tension_closure", s, static_cast<int>(in.closure.size()), positive);
  }
  return 0;
}

}  // namespace
}  // namespace cdra::bench

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: cdra_bench INPUT_FILE [REPEATS]\n");
    return 2;
  }
  cdra::bench::Inputs in;
  if (!cdra::bench::ReadInputs(argv[1], &in)) {
    std::fprintf(stderr, "cdra_bench: cannot read %s\n", argv[1]);
    return 2;
  }
  const int repeats = argc == 3 ? std::stoi(argv[2]) : 21;
  return cdra::bench::Run(in, repeats < 1 ? 1 : repeats);
}
