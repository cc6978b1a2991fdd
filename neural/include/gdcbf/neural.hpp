// Everything public of gdcbf::neural in one include.
#pragma once

#include "gdcbf/neural/adam.hpp"
#include "gdcbf/neural/agent.hpp"
#include "gdcbf/neural/agent_config.hpp"
#include "gdcbf/neural/batch_targets.hpp"
#include "gdcbf/neural/checkpoint.hpp"
#include "gdcbf/neural/dataset.hpp"
#include "gdcbf/neural/gaussian_actor.hpp"
#include "gdcbf/neural/mlp.hpp"
#include "gdcbf/neural/policy.hpp"
#include "gdcbf/neural/trainer.hpp"
#include "gdcbf/neural/trpo_lagrangian.hpp"
