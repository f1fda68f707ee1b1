// Tests of the shared pieces of ActorCriticLearner
// (sdk/learners/actor_critic_learner.h); the learners' own tests cover
// training and resume.
#include "learners/actor_critic_learner.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lfd {
namespace {

TEST(ActorCriticLearnerTest, EpisodeSummaryKeepsTheLastReturnWhenNoneEnded) {
  double last = 5;
  CurveRow row;
  ActorCriticLearner::summarize_episodes(rl::RolloutEpisodes(), &last, &row);
  EXPECT_EQ(last, 5);
  EXPECT_TRUE(std::isnan(row.train_return));
  rl::RolloutEpisodes eps;
  eps.returns = {1, 3};
  eps.lengths = {1, 1};
  eps.successes = 1;
  ActorCriticLearner::summarize_episodes(eps, &last, &row);
  EXPECT_EQ(last, 2);
  EXPECT_EQ(row.train_return, 2);
  EXPECT_EQ(row.train_success, 0.5);
}

}  // namespace
}  // namespace lfd
