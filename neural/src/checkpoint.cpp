#include "gdcbf/neural/checkpoint.hpp"

#include "gdcbf/core/input_error.hpp"

#include <H5Cpp.h>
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
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  try {
    H5::Exception::dontPrint();
    H5::H5File file(temporary, H5F_ACC_TRUNC);
    for (const auto& [name, values] : checkpoint.arrays) {
      hsize_t dims[1] = {hsize_t(values.size())};
      H5::DataSet ds = file.createDataSet(to_file_name(name), H5::PredType::IEEE_F64LE, H5::DataSpace(1, dims));
      if (values.size() > 0) ds.write(values.data(), H5::PredType::NATIVE_DOUBLE);
    }
    const H5::StrType text(H5::PredType::C_S1, H5T_VARIABLE);
    for (const auto& [key, value] : checkpoint.text)
      file.createAttribute(key, text, H5::DataSpace(H5S_SCALAR)).write(text, value);
    file.close();
  } catch (const H5::Exception& e) {
    std::remove(temporary.c_str());
    throw InputError(path, "", fmt::format("cannot write the checkpoint ({})", e.getDetailMsg()));
  }
  std::filesystem::rename(temporary, path);
}

Checkpoint read_checkpoint(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "", "no checkpoint here");
  Checkpoint c;
  try {
    H5::Exception::dontPrint();
    const H5::H5File file(path, H5F_ACC_RDONLY);
    for (hsize_t i = 0; i < file.getNumObjs(); ++i) {
      const std::string name = file.getObjnameByIdx(i);
      const H5::DataSet ds = file.openDataSet(name);
      const H5::DataSpace space = ds.getSpace();
      if (space.getSimpleExtentNdims() != 1) throw InputError(path, name, "expected a vector");
      hsize_t n = 0;
      space.getSimpleExtentDims(&n);
      Eigen::VectorXd v(static_cast<Eigen::Index>(n));
      if (n > 0) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
      c.arrays[from_file_name(name)] = std::move(v);
    }
    for (int i = 0; i < file.getNumAttrs(); ++i) {
      const H5::Attribute attribute = file.openAttribute(unsigned(i));
      std::string value;
      attribute.read(attribute.getStrType(), value);
      c.text[attribute.getName()] = value;
    }
  } catch (const H5::Exception& e) {
    throw InputError(path, "", fmt::format("not a readable checkpoint ({})", e.getDetailMsg()));
  }
  return c;
}

}  // namespace gdcbf::neural
