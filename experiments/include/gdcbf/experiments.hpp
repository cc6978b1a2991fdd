// Everything public of gdcbf::experiments in one include.
#pragma once

#include "gdcbf/experiments/audit_json.hpp"
#include "gdcbf/experiments/certify_run.hpp"
#include "gdcbf/experiments/check_report.hpp"
#include "gdcbf/experiments/collect.hpp"
#include "gdcbf/experiments/corrupt.hpp"
#include "gdcbf/experiments/critics_sample.hpp"
#include "gdcbf/experiments/dataset_summary.hpp"
#include "gdcbf/experiments/double_integrator_safe_set.hpp"
#include "gdcbf/experiments/dsrl_generator.hpp"
#include "gdcbf/experiments/evaluate.hpp"
#include "gdcbf/experiments/evaluation_json.hpp"
#include "gdcbf/experiments/model_dataset.hpp"
#include "gdcbf/experiments/online_expert.hpp"
#include "gdcbf/experiments/plots.hpp"
#include "gdcbf/experiments/report.hpp"
#include "gdcbf/experiments/run_task.hpp"
