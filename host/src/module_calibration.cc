// module_calibration.h: module self-calibration from cable lengths (thesis
// §6.3), our default method in Ceres (docs/calibration.md).
#include "cdra/calibration/module_calibration.h"

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <tuple>
#include <vector>

#include "bindings.h"
#include "convert.h"

namespace cdra::host {
namespace {

using Distance = std::tuple<int, int, double, double>;  // cables 0-based, mm

nb::dict Calibrate(const ModuleGeometryD& nominal, const VecX& home,
                   const MatX& rows, bool first_is_home,
                   bool estimate_drum_scale, double robust_loss_mm,
                   const std::vector<Distance>& distances, int max_iterations) {
  const int m = nominal.cables();
  Require(rows.cols() == m, "lengths: expected one column per cable");
  RequireFinite(rows, "lengths");
  Require((rows.array() > 0).all(), "lengths: must be positive");
  calibration::ModuleCalibrationOptions options;
  options.estimate_drum_scale = estimate_drum_scale;
  options.robust_loss_mm = robust_loss_mm;
  options.max_iterations = max_iterations;
  for (const auto& [a, b, mm, sigma] : distances) {
    Require(a >= 0 && a < m && b >= 0 && b < m && a != b,
            "platform distance: cables out of range");
    Require(mm > 0 && sigma > 0, "platform distance: must be positive");
    options.platform_distances.push_back({a, b, mm, sigma});
  }
  std::vector<core::CableVector<double>> data;
  for (int k = 0; k < rows.rows(); ++k) {
    data.push_back(ToCableVector(rows.row(k).transpose(), m, "lengths"));
  }
  calibration::ModuleCalibrationResult r;
  {
    nb::gil_scoped_release release;
    r = calibration::CalibrateModule(nominal, ToCableVector(home, m, "home"),
                                     data, first_is_home, options);
  }
  nb::dict out;
  out["base"] = ToMatX(r.geometry.base);
  out["platform"] = ToMatX(r.geometry.platform);
  out["length_offsets"] = VecX(r.length_offsets);
  out["drum_scales"] = VecX(r.drum_scales);
  nb::list rotations;
  for (const auto& rot : r.rotations) rotations.append(ToMatX(rot));
  out["rotations"] = rotations;
  out["names"] = r.names;
  out["values"] = VecX(r.values);
  out["sigma"] = VecX(r.sigma);
  out["covariance"] = MatX(r.covariance);
  out["residual_sigma_mm"] = r.residual_sigma_mm;
  out["singular_values"] = VecX(r.identifiability.singular_values);
  out["rank"] = r.identifiability.rank;
  out["parameters"] = r.identifiability.parameters;
  out["null_directions"] = MatX(r.identifiability.null_directions);
  out["rms_residual_mm"] = r.rms_residual_mm;
  out["initial_rms_residual_mm"] = r.initial_rms_residual_mm;
  out["iterations"] = r.iterations;
  out["converged"] = r.converged;
  out["message"] = r.message;
  return out;
}

}  // namespace

void BindModuleCalibration(nb::module_& m) {
  m.def("calibrate_module", &Calibrate, nb::arg("nominal"),
        nb::arg("home_lengths"), nb::arg("rows"), nb::arg("first_is_home"),
        nb::arg("estimate_drum_scale") = false, nb::arg("robust_loss_mm") = 0.0,
        nb::arg("platform_distances") = std::vector<Distance>{},
        nb::arg("max_iterations") = 100,
        "Module self-calibration (thesis §6.3, module_calibration.h): the "
        "fit of l = c + g |R p - b| to the reported lengths (rows x m, mm); "
        "a dict of the calibrated points (3 x m), offsets, drum scales, "
        "per-row rotations, one-sigma values, rank and null directions.");
  m.def(
      "module_in_gauge",
      [](const ModuleGeometryD& nominal, const ModuleGeometryD& g) {
        const ModuleGeometryD out = calibration::InGauge(nominal, g);
        return std::make_tuple(ToMatX(out.base), ToMatX(out.platform));
      },
      nb::arg("nominal"), nb::arg("geometry"),
      "The representative of `geometry` in the calibration's gauge "
      "(module_gauge.h): (base, platform), 3 x m each.");
}

}  // namespace cdra::host
