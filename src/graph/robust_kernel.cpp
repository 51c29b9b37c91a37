#include "rfidslam/graph/robust_kernel.hpp"

#include <cmath>
#include <stdexcept>

namespace rfidslam::graph {

KernelValue evaluate_kernel(const RobustKernel& kernel, double chi2) {
  const double d = kernel.delta;
  switch (kernel.type) {
    case RobustKernelType::kNone:
      return {chi2, 1.0};
    case RobustKernelType::kHuber: {
      if (chi2 <= d * d) return {chi2, 1.0};
      const double r = std::sqrt(chi2);
      return {2.0 * d * r - d * d, d / r};
    }
    case RobustKernelType::kCauchy: {
      const double d2 = d * d;
      return {d2 * std::log1p(chi2 / d2), 1.0 / (1.0 + chi2 / d2)};
    }
    case RobustKernelType::kDcs: {
      if (chi2 <= d) return {chi2, 1.0};
      const double scale = 2.0 * d / (d + chi2);
      return {d * (3.0 * chi2 - d) / (chi2 + d), scale * scale};
    }
    case RobustKernelType::kGemanMcClure:
    case RobustKernelType::kGnc: {
      const double scale = d / (d + chi2);
      return {d * chi2 / (d + chi2), scale * scale};
    }
  }
  return {chi2, 1.0};
}

bool kernel_applies(const RobustKernel& kernel, bool sequential_pose_edge) {
  return kernel.type != RobustKernelType::kNone &&
         !(kernel.odometry_exempt && sequential_pose_edge);
}

RobustKernelType parse_robust_kernel(const std::string& name) {
  if (name == "none") return RobustKernelType::kNone;
  if (name == "huber") return RobustKernelType::kHuber;
  if (name == "cauchy") return RobustKernelType::kCauchy;
  if (name == "dcs") return RobustKernelType::kDcs;
  if (name == "gm") return RobustKernelType::kGemanMcClure;
  if (name == "gnc") return RobustKernelType::kGnc;
  throw std::invalid_argument("unknown robust kernel '" + name +
                              "' (expected none, huber, cauchy, dcs, gm or gnc)");
}

const char* to_string(RobustKernelType type) {
  switch (type) {
    case RobustKernelType::kNone:
      return "none";
    case RobustKernelType::kHuber:
      return "huber";
    case RobustKernelType::kCauchy:
      return "cauchy";
    case RobustKernelType::kDcs:
      return "dcs";
    case RobustKernelType::kGemanMcClure:
      return "gm";
    case RobustKernelType::kGnc:
      return "gnc";
  }
  return "none";
}

}  // namespace rfidslam::graph
