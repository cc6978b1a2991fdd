// Checkpoints of a training run as HDF5: every array of the agent's state (parameters, Adam moments,
// counters) as a float64 dataset, and text (the configuration as JSON, the sampler's generator state,
// the data path) as string attributes. Written to a temporary file and renamed, so a crash or Ctrl-C
// never leaves a half-written checkpoint in place.
#pragma once

#include <Eigen/Core>

#include <map>
#include <string>

namespace gdcbf::neural {

struct Checkpoint {
  std::map<std::string, Eigen::VectorXd> arrays;
  std::map<std::string, std::string> text;
};

void write_checkpoint(const Checkpoint& checkpoint, const std::string& path);
// Throws InputError naming the file for a missing or unreadable checkpoint.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace gdcbf::neural
