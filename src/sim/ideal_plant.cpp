#include <cmath>
#include <string>

#include "holotrack/error.hpp"
#include "holotrack/sim/plant.hpp"

namespace holotrack::sim {

IdealPlant::IdealPlant(int dof) : theta_(Eigen::VectorXd::Zero(dof)) {}

void IdealPlant::reset(const Eigen::Ref<const Eigen::VectorXd>& theta0_rad) {
  if (theta0_rad.size() != theta_.size())
    throw Error({"", 0, "start"}, "expected " + std::to_string(theta_.size()) + " joint angles, got " +
                                      std::to_string(theta0_rad.size()));
  if (!theta0_rad.allFinite()) throw Error({"", 0, "start"}, "expected finite joint angles, got NaN or infinity");
  theta_ = theta0_rad;
  clock_.reset();
}

void IdealPlant::apply(const Eigen::Ref<const Eigen::VectorXd>& u_radps, double period_s) noexcept {
  theta_ += period_s * u_radps;  // theta' = u over the period
  clock_.advance(period_s);
}

}  // namespace holotrack::sim
