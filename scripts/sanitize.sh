#!/usr/bin/env bash
# Builds the asan preset (Debug, AddressSanitizer + UndefinedBehaviorSanitizer, no
# benchmarks) and runs the test suite under it: every test but the learning-quality ones
# (below). Leaks, memory errors and undefined behaviour all fail the run (see the asan test
# preset in CMakePresets.json).
#
#   scripts/sanitize.sh [extra ctest arguments]
#
# Works from any directory. Build tree: build/asan.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

"$root/scripts/bootstrap.sh"
cmake --preset asan > /dev/null
cmake --build --preset asan
# The learning-quality tests (a learner beats its baseline or solves a task at a training
# budget) run in the release suite; under the sanitizers they would spend a third of this
# phase's time on the same code paths their learners' other tests (resume bit for bit, gradient
# checks, refusals) already run sanitized. LFD_SANITIZE_ALL=1 runs them too.
# python_test_curves trains each of the twelve learners once, to check its curve file.
quality='^(python_test_curves|IrpoTest\.BeatsBehaviorCloningOnNoisyDemonstrations|SprinqlTest\.BeatsBcOnAllLevelsOnARankedBuiltinTask|SoftguideTest\.ReachesTheSparseGoalWherePpoDoesNot|VinsTest\.ValueIsConservativeOffTheDemosAndVinsRecoversWhereBcDoesNot|PpoLearnerTest\.GaussianPpoSolvesPendulum|BcLearning\.PointReachFromExpertReaches95Percent|BcLearning\.DiscreteMountainCarIsSolved|DwbcTest\.DiscriminatorTellsTheExpertApartAndThePolicyReachesTheFlag|PpoCartpole\.SolvesWithinBudget)$'
skip=()
if [[ ${LFD_SANITIZE_ALL:-0} != 1 ]]; then
  skip=(-E "$quality")
fi
ctest --preset asan -j2 --output-on-failure "${skip[@]}" "$@"
