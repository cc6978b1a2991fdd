// The DSRL HDF5 layout: a round trip, h5py's boolean flags, episodes and statistics, normalisation,
// and one test per kind of malformed file, each checking the one-line message names file and dataset.
#include "support/input_error_of.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/neural/dataset.hpp"

#include <H5Cpp.h>
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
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
  std::filesystem::remove(path);
  { std::ofstream(path) << "not hdf5"; }
  CHECK(error_of(path).rfind(path + ": not a readable HDF5 file", 0) == 0);
  std::filesystem::remove(path);
  CHECK(error_of(path) == path + ": no such file");
}
