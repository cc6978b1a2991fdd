// The scripted behaviour policies of each task family (collect.hpp's make_behaviour picks one).
#pragma once

#include "gdcbf/neural/tasks/circle_run.hpp"
#include "gdcbf/neural/tasks/collect.hpp"
#include "gdcbf/neural/tasks/point_goal.hpp"
#ifdef GDCBF_WITH_MUJOCO
#include "gdcbf/neural/tasks/mujoco_velocity.hpp"
#endif

#include <memory>

namespace gdcbf::neural::tasks {

std::unique_ptr<BehaviourPolicy> make_circle_run_behaviour(const CircleRun& task, double risk, double noise);
std::unique_ptr<BehaviourPolicy> make_point_goal_behaviour(const PointGoal& task, double risk, double noise);
#ifdef GDCBF_WITH_MUJOCO
std::unique_ptr<BehaviourPolicy> make_velocity_behaviour(const MujocoVelocity& task, double risk, double noise);
#endif

}  // namespace gdcbf::neural::tasks
