// A test's training on a team of one OpenMP thread, the team size restored afterwards. A step's numbers
// are the same bits on any team (neural_agent checks 1, 2 and 3 threads), so nothing is tested less;
// but a team of two beside another test under `ctest -j2` spins at every step's barriers for the core
// the other test holds, and the small networks of these tests make a step a few microseconds of work
// between barriers: Appendix D's training took 34 s alone and 86 s beside one busy core.
#pragma once

#include <omp.h>

namespace gdcbf::test {

class OneThreadTeam {
 public:
  OneThreadTeam() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~OneThreadTeam() { omp_set_num_threads(saved_); }
  OneThreadTeam(const OneThreadTeam&) = delete;
  OneThreadTeam& operator=(const OneThreadTeam&) = delete;

 private:
  int saved_;
};

}  // namespace gdcbf::test
