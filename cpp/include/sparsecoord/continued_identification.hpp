// Algorithm 1 continued while learning. Algorithm 1 identifies coordinated states once, from
// samples of the agents' individual policies; the coordinated policy that Algorithm 2 then
// learns can lead the agents into state pairs that sampling never visited (an agent that
// steps back to let another pass, on CIT), where no group exists, nothing is identified and
// the greedy agents collide. With an interval K > 0 the learning steps keep feeding the
// same grouped statistics, and every K learning episodes eq. (4) and the tau threshold are
// applied again to all of them; newly coordinated (s_i, j, s_j) are added (never removed).
// K = 0 is the paper's one-shot identification.
//
// A degree depends only on its own group's statistics, which change only by adding samples.
// So each identification keeps the degree of every group whose sample count has not changed
// since the last one and computes only the others: the same degrees, in the same order, as
// computing them all again, without eq. (4)'s transport solves for the groups learning did
// not visit, and without any work in the learning steps themselves.
#pragma once

#include "sparsecoord/coordination.hpp"
#include "sparsecoord/difference.hpp"
#include "sparsecoord/learner.hpp"
#include "sparsecoord/sampling.hpp"
#include "sparsecoord/solo_model.hpp"

#include <cstdint>
#include <vector>

namespace sparsecoord {

struct IdentificationRule {
  DegreeConfig degree;
  double tau = 0.2;
  ThresholdScope scope = ThresholdScope::Agent;
};

class ContinuedIdentification final : public StepObserver {
 public:
  // `samples`, `solo`, `metrics` and `coordination` must outlive the observer.
  ContinuedIdentification(SampleSet& samples, const std::vector<SoloModel>& solo, const std::vector<GroundCost>& metrics,
                          const IdentificationRule& rule, PairwiseCoordination& coordination,
                          std::int64_t interval);

  bool observe(const std::vector<int>& states_before, const std::vector<std::uint8_t>& absorbed_before,
               const std::vector<ActionIndex>& actions, const Game& game, const std::vector<MatrixRM>& local_q,
               std::vector<AugmentedTable>& augmented) override;

  std::int64_t identifications() const { return identifications_; }
  const std::vector<DegreeEntry>& degrees() const { return degrees_; }

 private:
  void identify_again();
  // Appends agent's degrees to next_degrees (and their groups' sample counts to next_totals),
  // reusing those of [from, to) in degrees_ whose counts did not change.
  void update_agent(int agent, std::size_t from, std::size_t to, std::vector<DegreeEntry>& next_degrees,
                    std::vector<std::int64_t>& next_totals);

  SampleSet& samples_;
  const std::vector<SoloModel>& solo_;
  const std::vector<GroundCost>& metrics_;
  IdentificationRule rule_;
  PairwiseCoordination& coordination_;
  std::int64_t interval_;
  std::int64_t episodes_ = 0;
  std::int64_t identifications_ = 0;
  std::vector<DegreeEntry> degrees_;  // by agent, s_i, j, s_j, as grouped_degrees orders them
  std::vector<std::int64_t> totals_;  // per entry of degrees_: its group's samples over all actions
};

// Adds every (s_i, j, s_j) of `from` to `to`; returns how many were new.
std::int64_t merge_into(PairwiseCoordination& to, const PairwiseCoordination& from);

}  // namespace sparsecoord
