// Rigid alignment in the plane: the SE(2) transform that best maps estimated points onto true
// points in the least-squares sense (closed form of Horn 1987 / Umeyama 1991, without scale).
#pragma once

#include <span>

#include "rfidslam/core/pose2.hpp"
#include "rfidslam/core/types.hpp"

namespace rfidslam::eval {

/// How an estimate is brought into the ground truth's frame before errors are measured.
enum class AlignmentMode {
  kNone,   ///< compare as given
  kRigid,  ///< least-squares SE(2) alignment of the positions
};

/// T_truth_estimate = argmin_T sum_i |truth_i - T * estimate_i|^2.
/// With one point (or all estimate points equal) the rotation is undetermined and set to 0.
/// Throws std::invalid_argument if the spans are empty or differ in length.
Pose2 align_rigid(std::span<const Vec2> estimate, std::span<const Vec2> truth);

}  // namespace rfidslam::eval
