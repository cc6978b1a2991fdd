// Builds a Model state by state: add a state, then its choices, each with its successors. Generators
// and readers use it so that the compact arrays are filled in one place.
#pragma once

#include "gdcbf/tabular/model.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>

namespace gdcbf::tabular {

// Refuses, with an InputError naming `source` and `position`, a model of these claimed sizes that does
// not fit the index type or would need more than the memory limit (core/memory_limit.hpp); readers
// and generators call it before allocating.
void check_model_size(double states, double choices, double transitions, const std::string& source,
                      const std::string& position);

class ModelBuilder {
 public:
  explicit ModelBuilder(std::string name = {}, double gamma = 0.99, double cost_scale = 1.0);

  void reserve(std::size_t states, std::size_t choices, std::size_t transitions);
  // States must be added in index order; choices belong to the last state added.
  Index add_state(std::string_view name, bool initial = false);
  // Every state's name at once, replacing those add_state gave (a reader that reads the names apart
  // from the states, as PRISM's .sta): one per state added.
  void set_state_names(StateNames names);
  // h defaults to the safety indicator of `cost` with the model's cost scale (core/indicator.hpp).
  Index add_choice(std::string_view action, double reward, double cost, std::optional<double> h = std::nullopt);
  void add_successor(Index state, double probability);
  // The same for many successors at once (a reader's choice collected whole): states[i], probabilities[i].
  void add_successors(std::span<const Index> states, std::span<const double> probabilities);
  Index num_states() const { return static_cast<Index>(model_.initial.size()); }

  // Appends what `rest` built: its first state becomes this builder's next, its action names are
  // merged into this builder's (new ones in the order `rest` met them), and its successors are taken
  // as they are, so `rest` must have named them in this builder's numbering. The result is the model
  // one builder adding both parts in turn would have made; `rest` is left empty. For readers that
  // build the parts of a file on separate threads.
  void append(ModelBuilder&& rest);

  // Closes the model; `validate` runs on it with `source` named in errors.
  Model finish(const std::string& source = "model");

  // Closes the model for a reader that checks every row as it reads it, as the PRISM and DRN readers
  // do (pending_choice.hpp): every state has a choice, every choice successors that are states, every
  // probability lies in (0, 1] and every choice's sum within validate's tolerance of 1, and h, reward
  // and cost are finite. Only validate_shape runs: validate's pass over the model found nothing those
  // checks had not (the fuzz targets run it on every model the readers accept), and it took 5 of the
  // csma-like model's 160 ms. A reader that adds numbers of its own afterwards (rewards) validates.
  Model finish_checked(const std::string& source);

 private:
  Model take_model();  // the model built so far, leaving the builder empty

  Model model_;
  std::unordered_map<std::string, Index> action_index_;
};

}  // namespace gdcbf::tabular
