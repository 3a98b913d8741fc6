"""Calibration (thesis chapter 6, docs/calibration.md): module self-calibration from cable lengths
(`module`) and the arm's POE calibration from measured tool poses (`arm`), solved in C++ with Ceres
(calibration/ beside the core, bound into cdra._core)."""

from cdra.calibration.module import ModuleCalibrationReport, read_lengths_csv, solve_module

__all__ = ["ModuleCalibrationReport", "read_lengths_csv", "solve_module"]
