#include "ismpc/support_frame.h"

#include <cmath>

namespace steplab::ismpc {

SupportFrame SupportFrame::Of(const walk::Footstep& foot) {
  SupportFrame f;
  f.origin_m = foot.position;
  f.yaw_rad = foot.yaw_rad;
  f.cos = std::cos(foot.yaw_rad);
  f.sin = std::sin(foot.yaw_rad);
  return f;
}

int SupportFrame::SupportFoot(const walk::FootstepPlan& plan, double t_s) {
  const walk::SupportPhase phase = walk::PhaseAt(plan, t_s);
  return phase.double_support ? phase.to : phase.stance;
}

FrameChange FrameChange::Between(const SupportFrame& from, const SupportFrame& to) {
  FrameChange c;
  if (from.yaw_rad != to.yaw_rad) {
    c.cos = std::cos(from.yaw_rad - to.yaw_rad);
    c.sin = std::sin(from.yaw_rad - to.yaw_rad);
  }
  // p_to = R_toᵀ(R_from p_from + o_from − o_to): the offset is where from's origin is in to.
  c.offset_m = to.PointToLocal(from.origin_m);
  return c;
}

void PlanToLocal(const SupportFrame& frame, const walk::FootstepPlan& world,
                 walk::FootstepPlan* local) {
  if (local->size() != world.size()) *local = world;
  local->double_support_fraction = world.double_support_fraction;
  for (int j = 0; j < world.size(); ++j) {
    const walk::Footstep& w = world.steps[j];
    walk::Footstep& l = local->steps[j];
    l.position = frame.PointToLocal(w.position);
    l.yaw_rad = w.yaw_rad - frame.yaw_rad;
    l.foot = w.foot;
    l.t_impact_s = w.t_impact_s;
  }
}

sim::PlantState StateToLocal(const SupportFrame& frame, const sim::PlantState& world) {
  sim::PlantState l = world;
  l.com = frame.PointToLocal(world.com);
  l.com_velocity = frame.VectorToLocal(world.com_velocity);
  l.zmp = frame.PointToLocal(world.zmp);
  l.dcm = frame.PointToLocal(world.dcm);
  l.swing.position = frame.PointToLocal(world.swing.position);
  l.swing.velocity = frame.VectorToLocal(world.swing.velocity);
  return l;
}

}  // namespace steplab::ismpc
