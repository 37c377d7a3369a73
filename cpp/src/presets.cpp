// The named configurations of every learner: the library's defaults and the paper preset,
// every rule as the paper writes it. The Python parameters read their defaults and paper
// values from here (sparsecoord.core_config), so a C++ program that starts from a preset
// runs the learner `train` runs under the same name. Each departure of the defaults is named,
// with its reason and measured effect, in docs/paper.md.
#include "sparsecoord/baselines.hpp"
#include "sparsecoord/cq.hpp"
#include "sparsecoord/ddl.hpp"
#include "sparsecoord/mtga.hpp"

namespace sparsecoord {
namespace {

// What the paper's Algorithm 2 does wherever the defaults depart from it: new and unvisited
// augmented entries at zero (line 16), rule (7) bootstrapping from the augmented entry, and
// the values the last learning episode left.
LearningConfig paper_learning(LearningConfig learning) {
  learning.init = AugmentedInit::Zero;
  learning.unvisited = AugmentedInit::Zero;
  learning.local_from_augmented = true;
  learning.average_last = 0.0;
  return learning;
}

// Algorithm 1 once, before learning, and no coordination from collisions.
DdlConfig paper_identification(DdlConfig config) {
  config.sampling.group_radius = kEveryPartner;
  config.reidentify_every = 0;
  config.coordinate_collisions = false;
  config.learning = paper_learning(config.learning);
  return config;
}

}  // namespace

LearningConfig ddl_learning_defaults() {
  LearningConfig learning;
  learning.init = AugmentedInit::Local;
  learning.unvisited = AugmentedInit::Local;
  learning.local_from_augmented = false;
  return learning;
}

DdlConfig DdlConfig::defaults() { return DdlConfig{}; }

DdlConfig DdlConfig::paper() { return paper_identification(defaults()); }

DdlConfig DdlConfig::ni_defaults() {
  DdlConfig config;
  config.knowledge = IndividualKnowledge::Sampling;
  config.sampling.epsilon = 0.9999;
  config.sampling.epsilon_decay = 0.99;
  config.sampling.epsilon_min = 0.1;
  config.sampling.learn = true;
  // Rule (7) as the paper writes it: DDL-NI's learned local values are not lifted by it
  // (docs/fidelity.md), so the defaults keep the paper's rule here.
  config.learning.local_from_augmented = true;
  return config;
}

DdlConfig DdlConfig::ni_paper() { return paper_identification(ni_defaults()); }

CqConfig CqConfig::defaults() { return CqConfig{}; }

// CQ-learning's own rules: new entries copy the local Q and the detector creates an entry
// where it augments, so only the averaging departs.
CqConfig CqConfig::paper() {
  CqConfig config;
  config.learning.average_last = 0.0;
  return config;
}

MtgaConfig MtgaConfig::defaults() { return MtgaConfig{}; }

MtgaConfig MtgaConfig::paper() {
  MtgaConfig config;
  config.sampling.group_radius = kEveryPartner;  // MTGA reads no grouped statistic: only their count moves
  config.tau = 0.2;
  config.learning = paper_learning(config.learning);
  return config;
}

BaselineConfig BaselineConfig::independent_defaults() { return BaselineConfig{}; }

// Independent learners never augment a state: only the averaging can depart.
BaselineConfig BaselineConfig::independent_paper() {
  BaselineConfig config;
  config.learning.average_last = 0.0;
  return config;
}

BaselineConfig BaselineConfig::joint_defaults() {
  BaselineConfig config;
  config.learning.init = AugmentedInit::Local;
  return config;
}

BaselineConfig BaselineConfig::joint_paper() {
  BaselineConfig config = joint_defaults();
  config.learning.unvisited = AugmentedInit::Zero;
  config.learning.average_last = 0.0;
  return config;
}

}  // namespace sparsecoord
