"""Calibration of the arm (thesis chapter 6), computed by the C++ library in calibration/ (Ceres),
bound into cdra._core: arm.py, the POE calibration of the arm's fixed transforms from measured
tool poses (§6.4)."""
