// A finite model's transitions as an offline dataset in the DSRL layout: one-hot observations of the
// state, one-hot actions (+1 for the choice's action label, -1 elsewhere), every choice `copies` times
// with a successor drawn from its distribution, no terminals. The bridge between the exact engine and
// the neural trainer: `gdcbf convert MODEL -o data.h5` and the tests that compare the two engines.
#pragma once

#include "gdcbf/neural/dataset.hpp"
#include "gdcbf/tabular/model.hpp"

#include <cstdint>

namespace gdcbf::experiments {

neural::Dataset dataset_of_model(const tabular::Model& model, std::size_t copies, std::uint64_t seed);

}  // namespace gdcbf::experiments
