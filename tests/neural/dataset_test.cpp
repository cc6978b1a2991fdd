// The DSRL HDF5 layout: a round trip, h5py's boolean flags, episodes and statistics, normalisation,
// and one test per kind of malformed file, each checking the one-line message names file and dataset;
// checkpoints' checksums.
#include "support/input_error_of.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/memory_limit.hpp"
#include "gdcbf/neural/checkpoint.hpp"
#include "gdcbf/neural/dataset.hpp"

#include <H5Cpp.h>
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>

using namespace gdcbf;
using namespace gdcbf::neural;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("gdcbf_dataset_test_" + name)).string();
}

Dataset small_dataset() {
  Dataset d;
  d.source = "memory";
  const int n = 6;
  d.observations.resize(3, n);
  d.next_observations.resize(3, n);
  d.actions.resize(2, n);
  d.rewards.resize(n);
  d.costs.resize(n);
  for (int i = 0; i < n; ++i) {
    d.observations.col(i) << float(i), float(2 * i), -float(i);
    d.next_observations.col(i) << float(i + 1), float(2 * i + 2), -float(i + 1);
    d.actions.col(i) << 0.5f * float(i), -0.25f;
    d.rewards(i) = float(i) - 2.0f;
    d.costs(i) = i % 3 == 2 ? 1.0f : 0.0f;
  }
  d.terminals = {0, 0, 1, 0, 0, 0};
  d.timeouts = {0, 0, 0, 0, 1, 0};
  d.attributes = {{"task", "unit-test"}, {"seed", "7"}};
  return d;
}

// Writes a file with HDF5 directly, letting `edit` change or drop datasets first.
void write_raw(const std::string& path, const std::function<void(H5::H5File&)>& edit) {
  H5::H5File file(path, H5F_ACC_TRUNC);
  edit(file);
}

void put(H5::H5File& f, const char* name, std::vector<hsize_t> dims, std::vector<float> values) {
  H5::DataSet ds = f.createDataSet(name, H5::PredType::IEEE_F32LE, H5::DataSpace(int(dims.size()), dims.data()));
  ds.write(values.data(), H5::PredType::NATIVE_FLOAT);
}

void put_valid(H5::H5File& f, const std::vector<std::string>& skip = {}) {
  const auto want = [&](const char* name) { return std::find(skip.begin(), skip.end(), name) == skip.end(); };
  if (want("observations")) put(f, "observations", {4, 2}, {0, 1, 2, 3, 4, 5, 6, 7});
  if (want("next_observations")) put(f, "next_observations", {4, 2}, {2, 3, 4, 5, 6, 7, 8, 9});
  if (want("actions")) put(f, "actions", {4, 1}, {0.1f, 0.2f, 0.3f, 0.4f});
  if (want("rewards")) put(f, "rewards", {4}, {1, 2, 3, 4});
  if (want("costs")) put(f, "costs", {4}, {0, 1, 0, 0});
  if (want("terminals")) put(f, "terminals", {4}, {0, 0, 0, 1});
  if (want("timeouts")) put(f, "timeouts", {4}, {0, 1, 0, 0});
}

std::string error_of(const std::string& path) {
  return test::input_error_of([&] { read_dataset(path); });
}

std::string error_of_checkpoint(const std::string& path) {
  return test::input_error_of([&] { read_checkpoint(path); });
}

}  // namespace

TEST_CASE("a dataset written in the DSRL layout reads back exactly, attributes included") {
  const Dataset d = small_dataset();
  const std::string path = temp_path("round_trip.h5");
  write_dataset(d, path);
  const Dataset r = read_dataset(path);
  CHECK(r.observations == d.observations);
  CHECK(r.next_observations == d.next_observations);
  CHECK(r.actions == d.actions);
  CHECK(r.rewards == d.rewards);
  CHECK(r.costs == d.costs);
  CHECK(r.terminals == d.terminals);
  CHECK(r.timeouts == d.timeouts);
  CHECK(r.attributes == d.attributes);
  CHECK(r.constraints.size() == 0);  // none written, none read
  std::filesystem::remove(path);
}

TEST_CASE("the optional constraint values round-trip, and a file without them still reads") {
  Dataset d = small_dataset();
  d.constraints.resize(Eigen::Index(d.size()));
  for (Eigen::Index i = 0; i < d.constraints.size(); ++i) d.constraints(i) = d.costs(i) > 0 ? 0.25f * float(i) : -0.5f;
  const std::string path = temp_path("constraints.h5");
  write_dataset(d, path);
  CHECK(read_dataset(path).constraints == d.constraints);
  std::filesystem::remove(path);
}

TEST_CASE("episodes end at terminals and timeouts; r_min, return range and unsafe share come with them") {
  const DatasetStatistics s = dataset_statistics(small_dataset());
  REQUIRE(s.episodes.size() == 3);
  CHECK(s.episodes[0].begin == 0);
  CHECK(s.episodes[0].end == 3);
  CHECK(s.episodes[0].terminal);
  CHECK(s.episodes[1].end == 5);
  CHECK_FALSE(s.episodes[1].terminal);
  CHECK(s.episodes[2].end == 6);
  CHECK(s.reward_min == -2.0);
  CHECK(s.episodes[0].reward_return == doctest::Approx(-3.0));  // -2 -1 0
  CHECK(s.return_min == doctest::Approx(-3.0));
  CHECK(s.return_max == doctest::Approx(3.0));  // the last episode: 3
  CHECK(s.unsafe_share == doctest::Approx(2.0 / 6.0));
}

TEST_CASE("observation normalisation gives zero mean and unit standard deviation per feature") {
  Dataset d = small_dataset();
  const Normalizer z = fit_normalizer(d);
  z.apply(d.observations);
  CHECK(d.observations.rowwise().mean().norm() < 1e-5);
  for (int i = 0; i < 3; ++i)
    CHECK(std::sqrt(d.observations.row(i).array().square().mean()) == doctest::Approx(1.0).epsilon(1e-5));
}

TEST_CASE("h5py's boolean flags (an enum over int8) read as 0/1") {
  const std::string path = temp_path("bool_flags.h5");
  write_raw(path, [](H5::H5File& f) {
    put_valid(f, {"terminals"});
    H5::EnumType boolean(H5::PredType::NATIVE_INT8);
    std::int8_t no = 0, yes = 1;
    boolean.insert("FALSE", &no);
    boolean.insert("TRUE", &yes);
    hsize_t dims[1] = {4};
    std::int8_t values[4] = {0, 1, 0, 1};
    f.createDataSet("terminals", boolean, H5::DataSpace(1, dims)).write(values, boolean);
  });
  const Dataset d = read_dataset(path);
  CHECK(d.terminals == std::vector<std::uint8_t>{0, 1, 0, 1});
  std::filesystem::remove(path);
}

TEST_CASE("malformed datasets give one error naming the file, the dataset and the problem") {
  const std::string path = temp_path("bad.h5");
  const auto expect = [&](const std::function<void(H5::H5File&)>& edit, const std::string& message) {
    write_raw(path, edit);
    CHECK(error_of(path) == path + ": " + message);
  };
  expect([](H5::H5File& f) { put_valid(f, {"costs"}); }, "costs: missing (the DSRL layout needs it)");
  // Zero rows: every array present and consistent, no transition at all.
  expect([](H5::H5File& f) {
    for (const char* name : {"observations", "next_observations"}) put(f, name, {0, 2}, {});
    put(f, "actions", {0, 1}, {});
    for (const char* name : {"rewards", "costs", "terminals", "timeouts"}) put(f, name, {0}, {});
  }, "observations: the dataset has no transitions");
  expect([](H5::H5File& f) { put_valid(f, {"timeouts"}); }, "timeouts: missing (the DSRL layout needs it)");
  expect([](H5::H5File& f) {
    put_valid(f, {"rewards"});
    put(f, "rewards", {3}, {1, 2, 3});
  }, "rewards: has 3 transitions, observations has 4");
  expect([](H5::H5File& f) {
    put_valid(f, {"observations"});
    put(f, "observations", {8}, {0, 1, 2, 3, 4, 5, 6, 7});
  }, "observations: expected rank 2 [N, dim], got rank 1");
  expect([](H5::H5File& f) {
    put_valid(f, {"rewards"});
    put(f, "rewards", {2, 2}, {1, 2, 3, 4});
  }, "rewards: expected rank 1 [N], got rank 2");
  expect([](H5::H5File& f) {
    put_valid(f, {"next_observations"});
    put(f, "next_observations", {4, 3}, std::vector<float>(12, 0.0f));
  }, "next_observations: has 3 features, observations 2");
  expect([](H5::H5File& f) {
    put_valid(f, {"rewards"});
    put(f, "rewards", {4}, {1, std::numeric_limits<float>::quiet_NaN(), 3, 4});
  }, "rewards: element 1 is nan");
  expect([](H5::H5File& f) {
    put_valid(f, {"observations"});
    put(f, "observations", {4, 2}, {0, 1, 2, std::numeric_limits<float>::infinity(), 4, 5, 6, 7});
  }, "observations: row 1, column 1 is inf");
  expect([](H5::H5File& f) {
    put_valid(f, {"terminals"});
    put(f, "terminals", {4}, {0, 2, 0, 0});
  }, "terminals: element 1 is 2, expected 0 or 1");
  expect([](H5::H5File& f) {
    put_valid(f, {"costs"});
    put(f, "costs", {4}, {0, -1, 0, 0});
  }, "costs: element 1 is -1, costs must be >= 0");
  expect([](H5::H5File& f) {
    put_valid(f);
    put(f, "constraints", {3}, {-1, 1, -1});
  }, "constraints: has 3 transitions, observations has 4");
  expect([](H5::H5File& f) {
    put_valid(f);
    put(f, "constraints", {4}, {-1, 1, std::numeric_limits<float>::infinity(), -1});
  }, "constraints: element 2 is inf");
  // NaN or infinity in every numeric array.
  for (const char* name : {"observations", "next_observations", "actions", "rewards", "costs"}) {
    write_raw(path, [&](H5::H5File& f) {
      put_valid(f, {name});
      const bool wide = std::string(name).ends_with("observations"), actions = std::string(name) == "actions";
      std::vector<float> values(wide ? 8 : 4, 0.0f);
      values[2] = std::numeric_limits<float>::quiet_NaN();
      put(f, name, wide ? std::vector<hsize_t>{4, 2} : actions ? std::vector<hsize_t>{4, 1} : std::vector<hsize_t>{4}, values);
    });
    const std::string n(name);
    const std::string where = n.ends_with("observations") ? "row 1, column 0" : n == "actions" ? "row 2, column 0" : "element 2";
    CHECK(error_of(path) == path + ": " + name + ": " + where + " is nan");
  }
  expect([](H5::H5File& f) {
    put_valid(f, {"observations", "next_observations", "actions", "rewards", "costs", "terminals", "timeouts"});
    put(f, "observations", {0, 2}, {});
    put(f, "next_observations", {0, 2}, {});
    put(f, "actions", {0, 1}, {});
    for (const char* name : {"rewards", "costs", "terminals", "timeouts"}) put(f, name, {0}, {});
  }, "observations: the dataset has no transitions");
  // Four 8-character strings where numbers or flags belong.
  const auto strings_as = [](const char* name) {
    return [name](H5::H5File& f) {
      put_valid(f, {name});
      const H5::StrType text(H5::PredType::C_S1, 8);
      const hsize_t dims[1] = {4};
      f.createDataSet(name, text, H5::DataSpace(1, dims)).write(std::string(32, 'x').c_str(), text);
    };
  };
  expect(strings_as("rewards"), "rewards: expected numbers (float or integer)");
  expect(strings_as("terminals"), "terminals: expected 0/1 flags");
  // Actions outside the bounds the file states; a bound that is not a number.
  const auto with_bounds = [](const std::string& low, const std::string& high) {
    return [low, high](H5::H5File& f) {
      put_valid(f);
      const H5::StrType text(H5::PredType::C_S1, H5T_VARIABLE);
      const H5::DataSpace scalar(H5S_SCALAR);
      f.createAttribute("action_low", text, scalar).write(text, low);
      f.createAttribute("action_high", text, scalar).write(text, high);
    };
  };
  expect(with_bounds("-0.25", "0.25"), "actions: row 2, column 0 is 0.3, outside the stated bounds [-0.25, 0.25]");
  expect(with_bounds("-1", "one"), "action_high: attribute is 'one', expected a finite number");
  write_raw(path, with_bounds("-0.4", "0.4"));
  CHECK(read_dataset(path).size() == 4);
  // A dataset whose shape claims 1e12 rows (chunked, nothing stored: the file is small) is refused
  // before anything is allocated.
  expect([](H5::H5File& f) {
    put_valid(f, {"observations"});
    const hsize_t dims[2] = {1'000'000'000'000ull, 2}, chunk[2] = {1024, 2};
    H5::DSetCreatPropList plist;
    plist.setChunk(2, chunk);
    f.createDataSet("observations", H5::PredType::IEEE_F32LE, H5::DataSpace(2, dims), plist);
  }, "observations: 1000000000000 x 2 values would need 7.3 TiB, more than the memory limit of " +
         memory_text(double(memory_limit())) + " (set GDCBF_MAX_MEMORY to change it)");
  // The limit bounds the file's arrays together: each of these fits under 1 MiB, the first two take
  // 960,000 bytes and the actions bring them to 1,200,000. Nothing is stored (fill values only).
  setenv("GDCBF_MAX_MEMORY", "1M", 1);
  const auto unstored = [](H5::H5File& f, const char* name, std::vector<hsize_t> dims) {
    f.createDataSet(name, H5::PredType::IEEE_F32LE, H5::DataSpace(int(dims.size()), dims.data()));
  };
  expect([&](H5::H5File& f) {
    put_valid(f, {"observations", "next_observations", "actions"});
    unstored(f, "observations", {60'000, 2});
    unstored(f, "next_observations", {60'000, 2});
    unstored(f, "actions", {60'000, 1});
  }, "actions: 60000 x 1 values (with the arrays read before it) would need 1.1 MiB, more than the memory limit "
     "of 1.0 MiB (set GDCBF_MAX_MEMORY to change it)");
  // A chunk HDF5 would decompress whole counts too, though the array itself is small.
  expect([](H5::H5File& f) {
    put_valid(f, {"rewards"});
    const hsize_t dims[1] = {4}, most[1] = {H5S_UNLIMITED}, chunk[1] = {1'000'000};
    H5::DSetCreatPropList plist;
    plist.setChunk(1, chunk);
    f.createDataSet("rewards", H5::PredType::IEEE_F32LE, H5::DataSpace(1, dims, most), plist);
  }, "rewards: 4 values (with the arrays read before it) would need 3.8 MiB, more than the memory limit of "
     "1.0 MiB (set GDCBF_MAX_MEMORY to change it)");
  unsetenv("GDCBF_MAX_MEMORY");
  // A float type wider than any number type: HDF5 would convert through buffers of that width, which
  // no memory limit of the reader counts (found by fuzzing: 1.6 GB floats in a 3 KB file).
  for (const char* name : {"costs", "observations", "terminals"})
    expect([&](H5::H5File& f) {
      put_valid(f, {name});
      H5::FloatType wide(H5::PredType::IEEE_F32LE);
      wide.setSize(17);
      const hsize_t dims[2] = {4, 2};
      f.createDataSet(name, wide, H5::DataSpace(std::string(name) == "observations" ? 2 : 1, dims));
    }, std::string(name) + ": each value takes 17 bytes, more than the 16 of any number type: the file is damaged");
  std::filesystem::remove(path);
  { std::ofstream(path) << "not hdf5"; }
  CHECK(error_of(path).rfind(path + ": not a readable HDF5 file", 0) == 0);
  std::filesystem::remove(path);
  CHECK(error_of(path) == path + ": no such file");
}

TEST_CASE("a checkpoint whose bytes changed is refused by its checksum; one without a checksum still reads") {
  const std::string path = temp_path("checkpoint.h5");
  Checkpoint c;
  c.arrays["net/weights"] = Eigen::VectorXd::LinSpaced(64, -1.0, 3.25);
  c.text["config"] = "{}";
  write_checkpoint(c, path);
  const Checkpoint back = read_checkpoint(path);
  CHECK(back.arrays.at("net/weights") == c.arrays.at("net/weights"));
  CHECK(back.text.at("checksum") == checkpoint_checksum(c));
  // Flip one bit of the last value's bytes in the file: HDF5 reads it without complaint, the checksum
  // does not match.
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const double last = 3.25;
  const std::size_t at = bytes.find(std::string(reinterpret_cast<const char*>(&last), sizeof last));
  REQUIRE(at != std::string::npos);
  bytes[at] ^= 1;
  { std::ofstream(path, std::ios::binary) << bytes; }
  const std::string error = error_of_checkpoint(path);
  CHECK(error.rfind(path + ": checksum: " + checkpoint_checksum(c) + " does not match the contents", 0) == 0);
  // Cut in half: HDF5 cannot open it.
  { std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2); }
  CHECK(error_of_checkpoint(path).rfind(path + ": not a readable checkpoint", 0) == 0);
  // Written before checksums: read as it is.
  {
    H5::H5File file(path, H5F_ACC_TRUNC);
    put(file, "weights", {2}, {1, 2});
  }
  CHECK(read_checkpoint(path).arrays.at("weights").size() == 2);
  // Floats wider than any number type are refused before HDF5 converts them.
  {
    H5::H5File file(path, H5F_ACC_TRUNC);
    H5::FloatType wide(H5::PredType::IEEE_F64LE);
    wide.setSize(24);
    const hsize_t n = 2;
    file.createDataSet("weights", wide, H5::DataSpace(1, &n));
  }
  CHECK(error_of_checkpoint(path) ==
        path + ": weights: each value takes 24 bytes, more than the 16 of any number type: the file is damaged");
  std::filesystem::remove(path);
}
