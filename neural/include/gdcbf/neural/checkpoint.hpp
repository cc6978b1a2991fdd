// Checkpoints of a training run as HDF5: every array of the agent's state (parameters, Adam moments,
// counters) as a float64 dataset, and text (the configuration as JSON, the sampler's generator state,
// the data path) as string attributes. Written to a temporary file and renamed, so a crash or Ctrl-C
// never leaves a half-written checkpoint in place. A "checksum" attribute (CRC-32 of every array and
// text) makes a damaged file an error instead of numbers; files from before it have none.
#pragma once

#include <Eigen/Core>

#include <map>
#include <span>
#include <string>

namespace gdcbf::neural {

struct Checkpoint {
  std::map<std::string, Eigen::VectorXd> arrays;
  std::map<std::string, std::string> text;
};

void write_checkpoint(const Checkpoint& checkpoint, const std::string& path);
// Throws InputError naming the file for a missing, unreadable or damaged checkpoint.
Checkpoint read_checkpoint(const std::string& path);
// The same from an HDF5 file image in memory (`source` names it in errors).
Checkpoint read_checkpoint_image(std::span<const char> image, const std::string& source);
// "crc32:XXXXXXXX" over the arrays (name, length, values) and every text but the checksum itself.
std::string checkpoint_checksum(const Checkpoint& checkpoint);

}  // namespace gdcbf::neural
