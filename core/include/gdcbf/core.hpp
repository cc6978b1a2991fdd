// Everything public of gdcbf::core in one include.
#pragma once

#include "gdcbf/core/class_k.hpp"
#include "gdcbf/core/elementwise.hpp"
#include "gdcbf/core/error_bound.hpp"
#include "gdcbf/core/indicator.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/losses.hpp"
#include "gdcbf/core/psi.hpp"
#include "gdcbf/core/statistics.hpp"
#include "gdcbf/core/targets.hpp"
#include "gdcbf/core/terminal.hpp"
