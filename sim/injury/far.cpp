#include "sim/injury/far.hpp"

namespace crashreel::injury {

std::vector<FarCheck> FarChecks(const FarMeasures& m) {
  std::vector<FarCheck> checks;
  auto add = [&](std::string measure, double value, double limit, std::string unit) {
    checks.push_back({std::move(measure), value, limit, std::move(unit), value <= limit});
  };
  if (m.hic) add("HIC", *m.hic, kFarHicLimit, "");
  if (m.lumbar_compression_lb)
    add("lumbar compression", *m.lumbar_compression_lb, kFarLumbarCompressionLimitLb, "lb");
  const bool several = m.strap_tension_lb.size() > 1;
  for (std::size_t k = 0; k < m.strap_tension_lb.size(); ++k)
    add(several ? "upper-torso strap " + std::to_string(k + 1) : "upper-torso strap",
        m.strap_tension_lb[k], kFarSingleStrapLimitLb, "lb");
  if (m.dual_strap_total_lb)
    add("upper-torso straps total", *m.dual_strap_total_lb, kFarDualStrapLimitLb, "lb");
  const bool two = m.femur_compression_lb.size() > 1;
  for (std::size_t k = 0; k < m.femur_compression_lb.size(); ++k)
    add(two ? "femur compression " + std::to_string(k + 1) : "femur compression",
        m.femur_compression_lb[k], kFarFemurCompressionLimitLb, "lb");
  return checks;
}

}  // namespace crashreel::injury
