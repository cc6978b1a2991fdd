// The agent's state as named arrays, for checkpoints: every network's parameters, its Adam moments
// and step count, the target networks, and the step; one visitor walks them for writing and reading
// so the two cannot disagree on names or order.
#include "gdcbf/neural/agent.hpp"

#include <fmt/format.h>

#include <map>
#include <stdexcept>
#include <string>

namespace gdcbf::neural {

template <class Self, class F>
void Agent::visit_state(Self& self, F&& f) {
  for (std::size_t k = 0; k < self.qh_.size(); ++k) {
    f(fmt::format("q_h{}/parameters", k), self.qh_[k].net.parameters());
    f(fmt::format("q_h{}", k), self.qh_[k].adam);
    f(fmt::format("q_h{}/target", k), self.qh_target_[k].parameters());
    f(fmt::format("q_r{}/parameters", k), self.qr_[k].net.parameters());
    f(fmt::format("q_r{}", k), self.qr_[k].adam);
    f(fmt::format("q_r{}/target", k), self.qr_target_[k].parameters());
  }
  f(std::string("v_h/parameters"), self.vh_.net.parameters());
  f(std::string("v_h"), self.vh_.adam);
  f(std::string("v_r/parameters"), self.vr_.net.parameters());
  f(std::string("v_r"), self.vr_.adam);
  f(std::string("actor/parameters"), self.actor_.network().parameters());
  f(std::string("actor"), self.actor_adam_);
  f(std::string("actor/log_std"), self.actor_.log_std_parameter());
  f(std::string("actor/log_std"), self.log_std_adam_);
}

namespace {

using State = std::map<std::string, Eigen::VectorXd>;

struct Writer {
  State& s;
  void operator()(const std::string& name, const FloatVector& v) const { s[name] = v.cast<double>(); }
  void operator()(const std::string& name, const AdamState<float>& a) const {
    (*this)(name + "/adam_m", a.m);
    (*this)(name + "/adam_v", a.v);
    s[name + "/adam_steps"] = Eigen::VectorXd::Constant(1, double(a.steps));
  }
};

struct Reader {
  const State& s;
  const Eigen::VectorXd& find(const std::string& name, Eigen::Index size) const {
    const auto it = s.find(name);
    if (it == s.end()) throw std::invalid_argument("checkpoint lacks " + name);
    if (it->second.size() != size)
      throw std::invalid_argument(fmt::format("checkpoint's {} has {} values, the network {}", name, it->second.size(), size));
    return it->second;
  }
  void operator()(const std::string& name, FloatVector& v) const { v = find(name, v.size()).cast<float>(); }
  void operator()(const std::string& name, AdamState<float>& a) const {
    (*this)(name + "/adam_m", a.m);
    (*this)(name + "/adam_v", a.v);
    a.steps = std::int64_t(find(name + "/adam_steps", 1)(0));
  }
};

}  // namespace

std::map<std::string, Eigen::VectorXd> Agent::state() const {
  State s;
  visit_state(*this, Writer{s});
  s["steps"] = Eigen::VectorXd::Constant(1, double(steps_));
  return s;
}

void Agent::set_state(const std::map<std::string, Eigen::VectorXd>& s) {
  const Reader reader{s};
  visit_state(*this, reader);
  steps_ = std::int64_t(reader.find("steps", 1)(0));
}

}  // namespace gdcbf::neural
