#include "gdcbf/neural/checkpoint.hpp"

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/memory_limit.hpp"
#include "h5_attributes.hpp"
#include "h5_image.hpp"
#include "h5_numbers.hpp"

#include <H5Cpp.h>
#include <boost/crc.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace gdcbf::neural {
namespace {

// HDF5 would read '/' as groups; names keep their slashes as dots in the file.
std::string to_file_name(std::string name) {
  for (char& c : name)
    if (c == '/') c = '.';
  return name;
}
std::string from_file_name(std::string name) {
  for (char& c : name)
    if (c == '.') c = '/';
  return name;
}

}  // namespace

void write_checkpoint(const Checkpoint& checkpoint, const std::string& path) {
  std::vector<char> image;
  try {
    H5::Exception::dontPrint();
    H5::H5File file = create_file_in_memory(path);
    // Without the objects' time stamps, the same contents make the same bytes (archived snapshots).
    H5::DSetCreatPropList untimed;
    H5Pset_obj_track_times(untimed.getId(), false);
    for (const auto& [name, values] : checkpoint.arrays) {
      hsize_t dims[1] = {hsize_t(values.size())};
      H5::DataSet ds = file.createDataSet(to_file_name(name), H5::PredType::IEEE_F64LE, H5::DataSpace(1, dims), untimed);
      if (values.size() > 0) ds.write(values.data(), H5::PredType::NATIVE_DOUBLE);
    }
    const H5::StrType text(H5::PredType::C_S1, H5T_VARIABLE);
    for (const auto& [key, value] : checkpoint.text)
      if (key != "checksum") file.createAttribute(key, text, H5::DataSpace(H5S_SCALAR)).write(text, value);
    file.createAttribute("checksum", text, H5::DataSpace(H5S_SCALAR)).write(text, checkpoint_checksum(checkpoint));
    image = file_image_of(file);
    file.close();
  } catch (const H5::Exception& e) {
    throw InputError(path, "", fmt::format("cannot write the checkpoint ({})", e.getDetailMsg()));
  }
  write_file_atomically(path, [&](std::ostream& out) { out.write(image.data(), std::streamsize(image.size())); });
}

std::string checkpoint_checksum(const Checkpoint& c) {
  boost::crc_32_type crc;
  for (const auto& [name, values] : c.arrays) {
    crc.process_bytes(name.data(), name.size() + 1);  // with its terminator, so names cannot run together
    const std::uint64_t n = std::uint64_t(values.size());
    crc.process_bytes(&n, sizeof n);
    crc.process_bytes(values.data(), std::size_t(values.size()) * sizeof(double));
  }
  for (const auto& [key, value] : c.text) {
    if (key == "checksum") continue;
    crc.process_bytes(key.data(), key.size() + 1);
    crc.process_bytes(value.data(), value.size() + 1);
  }
  return fmt::format("crc32:{:08x}", crc.checksum());
}

namespace {

Checkpoint read_from(const H5::H5File& file, const std::string& path) {
  Checkpoint c;
  for (hsize_t i = 0; i < file.getNumObjs(); ++i) {
    const std::string name = file.getObjnameByIdx(i);
    if (file.childObjType(name) != H5O_TYPE_DATASET) throw InputError(path, name, "expected a dataset");
    const H5::DataSet ds = file.openDataSet(name);
    const H5::DataSpace space = ds.getSpace();
    if (space.getSimpleExtentNdims() != 1) throw InputError(path, name, "expected a vector");
    if (ds.getTypeClass() != H5T_FLOAT) throw InputError(path, name, "expected floating-point numbers");
    check_number_width(ds, path, name);
    hsize_t n = 0;
    space.getSimpleExtentDims(&n);
    check_memory(double(n), sizeof(double), path, name, fmt::format("{} values", n));
    // Checkpoints are written whole and uncompressed: fewer stored bytes than values means damage
    // (and a tiny file cannot make the reader fill a huge array; found by fuzzing).
    if (ds.getStorageSize() < n * ds.getDataType().getSize())
      throw InputError(path, name, fmt::format("stores {} bytes for {} values: the file is damaged", ds.getStorageSize(), n));
    Eigen::VectorXd v(static_cast<Eigen::Index>(n));
    if (n > 0) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
    c.arrays[from_file_name(name)] = std::move(v);
  }
  for (const H5Attribute& a : read_root_attributes(file, path)) {
    if (!a.text) throw InputError(path, a.name, "expected a text attribute");
    c.text[a.name] = a.value;
  }
  if (const auto it = c.text.find("checksum"); it != c.text.end())
    if (const std::string computed = checkpoint_checksum(c); it->second != computed)
      throw InputError(path, "checksum",
                       fmt::format("{} does not match the contents ({}): the file is damaged", it->second, computed));
  return c;
}

// From a file that `open` opens (on disk or in memory), HDF5's errors named after `source`.
template <class Open>
Checkpoint read_opened(Open open, const std::string& source) {
  try {
    H5::Exception::dontPrint();
    return read_from(open(), source);
  } catch (const H5::Exception& e) {
    throw InputError(source, "", fmt::format("not a readable checkpoint ({})", e.getDetailMsg()));
  }
}

}  // namespace

Checkpoint read_checkpoint(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "", "no checkpoint here");
  return read_opened([&] { return H5::H5File(path, H5F_ACC_RDONLY); }, path);
}

Checkpoint read_checkpoint_image(std::span<const char> image, const std::string& source) {
  return read_opened([&] { return open_file_image(image, source); }, source);
}

}  // namespace gdcbf::neural
