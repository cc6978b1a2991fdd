// The DSRL HDF5 layout read and written (the file on disk or an image in memory), every array checked
// for shape, numbers and the memory budget while it is read; validate (dataset_validation.cpp) then
// checks the dataset as a whole.
#include "gdcbf/neural/dataset.hpp"

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/memory_limit.hpp"
#include "h5_attributes.hpp"
#include "h5_image.hpp"
#include "h5_numbers.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace gdcbf::neural {
namespace {

struct Shape {
  int rank = 0;
  hsize_t rows = 0, cols = 1;
};

Shape shape_of(const H5::DataSet& ds) {
  const H5::DataSpace space = ds.getSpace();
  Shape s;
  s.rank = space.getSimpleExtentNdims();
  hsize_t dims[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  if (s.rank > 0 && s.rank <= 8) space.getSimpleExtentDims(dims);
  s.rows = s.rank > 0 ? dims[0] : 1;
  s.cols = s.rank > 1 ? dims[1] : 1;
  return s;
}

H5::DataSet open(const H5::H5File& file, const std::string& path, const char* name) {
  if (H5Lexists(file.getId(), name, H5P_DEFAULT) <= 0) throw InputError(path, name, "missing (the DSRL layout needs it)");
  return file.openDataSet(name);
}

// The memory limit bounds what the whole file makes the reader allocate, not each array on its own: a
// file of 3 KB can declare seven arrays of fill values (storage never allocated) that each fit under
// the limit and together take seven times it (found by fuzzing: 1.8 GB under a limit of 256 MiB).
class ArrayBudget {
 public:
  explicit ArrayBudget(const std::string& path) : path_(path) {}

  // Before allocating `count` items of `bytes_each` for `name`, the largest chunk HDF5 may decompress
  // for it included.
  void claim(const H5::DataSet& ds, const char* name, double count, double bytes_each, const std::string& what) {
    const double bytes = count * bytes_each + chunk_bytes(ds);
    check_memory(used_ + bytes, 1, path_, name, used_ > 0 ? what + " (with the arrays read before it)" : what);
    used_ += bytes;
  }

 private:
  static double chunk_bytes(const H5::DataSet& ds) {
    const H5::DSetCreatPropList plist = ds.getCreatePlist();
    if (plist.getLayout() != H5D_CHUNKED) return 0;
    hsize_t dims[H5S_MAX_RANK];
    const int rank = plist.getChunk(H5S_MAX_RANK, dims);
    double bytes = double(ds.getDataType().getSize());
    for (int i = 0; i < rank; ++i) bytes *= double(dims[i]);
    return bytes;
  }

  const std::string& path_;
  double used_ = 0;
};

// Floats or integers, no wider than any number type.
void check_numbers(const H5::DataSet& ds, const std::string& path, const char* name) {
  if (ds.getTypeClass() != H5T_FLOAT && ds.getTypeClass() != H5T_INTEGER)
    throw InputError(path, name, "expected numbers (float or integer)");
  check_number_width(ds, path, name);
}

// A [N, width] float matrix, stored transposed (one transition per column); rank 1 counts as width 1.
FloatMatrix read_matrix(const H5::H5File& file, const std::string& path, ArrayBudget& budget, const char* name,
                        bool allow_rank1) {
  const H5::DataSet ds = open(file, path, name);
  const Shape s = shape_of(ds);
  if (!(s.rank == 2 || (allow_rank1 && s.rank == 1)))
    throw InputError(path, name, fmt::format("expected rank 2 [N, dim], got rank {}", s.rank));
  check_numbers(ds, path, name);
  budget.claim(ds, name, double(s.rows) * double(s.cols), sizeof(float), fmt::format("{} x {} values", s.rows, s.cols));
  FloatMatrix m(Eigen::Index(s.cols), Eigen::Index(s.rows));
  if (m.size() > 0) ds.read(m.data(), H5::PredType::NATIVE_FLOAT);
  return m;
}

FloatVector read_vector(const H5::H5File& file, const std::string& path, ArrayBudget& budget, const char* name) {
  const H5::DataSet ds = open(file, path, name);
  const Shape s = shape_of(ds);
  if (!(s.rank == 1 || (s.rank == 2 && s.cols == 1)))
    throw InputError(path, name, fmt::format("expected rank 1 [N], got rank {}", s.rank));
  check_numbers(ds, path, name);
  budget.claim(ds, name, double(s.rows), sizeof(float), fmt::format("{} values", s.rows));
  FloatVector v(Eigen::Index(s.rows));
  if (v.size() > 0) ds.read(v.data(), H5::PredType::NATIVE_FLOAT);
  return v;
}

// Flags as numbers or as h5py's booleans (an enum over a one-byte integer).
std::vector<std::uint8_t> read_flags(const H5::H5File& file, const std::string& path, ArrayBudget& budget,
                                     const char* name) {
  const H5::DataSet ds = open(file, path, name);
  const Shape s = shape_of(ds);
  if (!(s.rank == 1 || (s.rank == 2 && s.cols == 1)))
    throw InputError(path, name, fmt::format("expected rank 1 [N], got rank {}", s.rank));
  // The flags, the values they are read as, and an enum's raw bytes.
  budget.claim(ds, name, double(s.rows), sizeof(double) + 2, fmt::format("{} flags", s.rows));
  std::vector<std::uint8_t> flags(s.rows);
  std::vector<double> values(s.rows);
  if (ds.getTypeClass() == H5T_ENUM) {
    const H5::DataType type = ds.getDataType();
    if (type.getSize() != 1) throw InputError(path, name, "an enum flag must be one byte (h5py's bool)");
    std::vector<std::int8_t> raw(s.rows);
    if (!raw.empty()) ds.read(raw.data(), type);
    std::copy(raw.begin(), raw.end(), values.begin());
  } else if (ds.getTypeClass() == H5T_FLOAT || ds.getTypeClass() == H5T_INTEGER) {
    check_number_width(ds, path, name);
    if (!values.empty()) ds.read(values.data(), H5::PredType::NATIVE_DOUBLE);
  } else {
    throw InputError(path, name, "expected 0/1 flags");
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i] != 0.0 && values[i] != 1.0)
      throw InputError(path, name, fmt::format("element {} is {}, expected 0 or 1", i, values[i]));
    flags[i] = values[i] != 0.0;
  }
  return flags;
}

void write_matrix(H5::H5File& file, const char* name, const FloatMatrix& m, bool as_vector) {
  hsize_t dims[2] = {as_vector ? hsize_t(m.size()) : hsize_t(m.cols()), hsize_t(m.rows())};
  const H5::DataSpace space(as_vector ? 1 : 2, dims);
  H5::DataSet ds = file.createDataSet(name, H5::PredType::IEEE_F32LE, space);
  if (m.size() > 0) ds.write(m.data(), H5::PredType::NATIVE_FLOAT);
}

void write_flags(H5::H5File& file, const char* name, const std::vector<std::uint8_t>& flags) {
  hsize_t dims[1] = {hsize_t(flags.size())};
  const H5::DataSpace space(1, dims);
  H5::DataSet ds = file.createDataSet(name, H5::PredType::STD_U8LE, space);
  if (!flags.empty()) ds.write(flags.data(), H5::PredType::NATIVE_UINT8);
}

}  // namespace

namespace {

Dataset read_from(const H5::H5File& file, const std::string& path) {
  Dataset d;
  d.source = path;
  ArrayBudget budget(path);
  d.observations = read_matrix(file, path, budget, "observations", false);
  d.next_observations = read_matrix(file, path, budget, "next_observations", false);
  d.actions = read_matrix(file, path, budget, "actions", true);
  d.rewards = read_vector(file, path, budget, "rewards");
  d.costs = read_vector(file, path, budget, "costs");
  if (file.nameExists("constraints")) d.constraints = read_vector(file, path, budget, "constraints");
  d.terminals = read_flags(file, path, budget, "terminals");
  d.timeouts = read_flags(file, path, budget, "timeouts");
  for (const H5Attribute& a : read_root_attributes(file, path))
    if (a.text) d.attributes[a.name] = a.value;
  return d;
}

// From a file that `open` opens (on disk or in memory), HDF5's errors named after `source`.
template <class Open>
Dataset read_opened(Open open, const std::string& source) {
  Dataset d;
  try {
    H5::Exception::dontPrint();
    d = read_from(open(), source);
  } catch (const H5::Exception& e) {
    throw InputError(source, "", fmt::format("not a readable HDF5 file ({})", e.getDetailMsg()));
  }
  validate(d);
  return d;
}

}  // namespace

Dataset read_dataset(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "", "no such file");
  return read_opened([&] { return H5::H5File(path, H5F_ACC_RDONLY); }, path);
}

Dataset read_dataset_image(std::span<const char> image, const std::string& source) {
  return read_opened([&] { return open_file_image(image, source); }, source);
}

void write_dataset(const Dataset& d, const std::string& path) {
  validate(d);
  std::vector<char> image;
  try {
    H5::Exception::dontPrint();
    H5::H5File file = create_file_in_memory(path);
    write_matrix(file, "observations", d.observations, false);
    write_matrix(file, "next_observations", d.next_observations, false);
    write_matrix(file, "actions", d.actions, false);
    write_matrix(file, "rewards", d.rewards, true);
    write_matrix(file, "costs", d.costs, true);
    if (d.constraints.size() > 0) write_matrix(file, "constraints", d.constraints, true);
    write_flags(file, "terminals", d.terminals);
    write_flags(file, "timeouts", d.timeouts);
    const H5::StrType text(H5::PredType::C_S1, H5T_VARIABLE);
    const H5::DataSpace scalar(H5S_SCALAR);
    for (const auto& [key, value] : d.attributes) file.createAttribute(key, text, scalar).write(text, value);
    image = file_image_of(file);
    file.close();
  } catch (const H5::Exception& e) {
    throw InputError(path, "", fmt::format("cannot write ({})", e.getDetailMsg()));
  }
  write_file_atomically(path, [&](std::ostream& out) { out.write(image.data(), std::streamsize(image.size())); });
}

}  // namespace gdcbf::neural
