// Fixed-capacity Eigen types shared by the whole core.
//
// Every matrix whose size depends on the number of cables m is an Eigen
// matrix with a *dynamic* size but a *fixed maximum* (kMaxCables): Eigen
// stores it inline, so resizing within the maximum never touches the heap.
// That keeps the core allocation-free on the MCU while one template serves
// any m >= n + 1 (thesis §3.1.2: an n-DOF CDPM needs at least n+1 cables).
#ifndef CDRA_CORE_TYPES_H_
#define CDRA_CORE_TYPES_H_

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace cdra::core {

// Most cables one module may have. The prototype uses 2 (elbow) and 6
// (shoulder, wrist); 8 leaves room for the 6-3 and 4-cable variants.
inline constexpr int kMaxCables = 8;

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Mat4 = Eigen::Matrix<T, 4, 4>;
template <typename T>
using Vec6 = Eigen::Matrix<T, 6, 1>;
template <typename T>
using Mat6 = Eigen::Matrix<T, 6, 6>;

// One value per cable (lengths, tensions, spooling rates): m x 1.
template <typename T>
using CableVector =
    Eigen::Matrix<T, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxCables, 1>;

// One 3-vector per cable, as columns: 3 x m.
template <typename T>
using CablePoints =
    Eigen::Matrix<T, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxCables>;

// Joint coordinates of one module: alpha (n = 1) or (phi, theta, sigma)
// (n = 3).
template <typename T>
using JointVector = Eigen::Matrix<T, Eigen::Dynamic, 1, Eigen::ColMajor, 3, 1>;

// Cable structure matrix A (4.1): n x m.
template <typename T>
using StructureMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic,
                                      Eigen::ColMajor, 3, kMaxCables>;

// Jacobian J_// (3.21): m x n.
template <typename T>
using CableJacobian = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic,
                                    Eigen::ColMajor, kMaxCables, 3>;

// Null-space basis of A (4.8): m x (m - n).
template <typename T>
using NullSpaceBasis = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic,
                                     Eigen::ColMajor, kMaxCables, kMaxCables>;

}  // namespace cdra::core

#endif  // CDRA_CORE_TYPES_H_
