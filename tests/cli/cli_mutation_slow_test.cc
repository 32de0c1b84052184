// Every argument of every subcommand's command line, systematically mutated (tests/cli/cli_mutation.h): each
// mutant is refused in one line or runs to a sound report; nothing crashes, hangs, prints a NaN or changes an input
// file. In the main suite; the sanitizer pass runs a seeded sample (cli_mutation_test.cc).
#include "cli/cli_mutation_bases.h"

namespace {

using oms::testing::MutationBase;

class CliMutation : public ::testing::TestWithParam<MutationBase> {};

TEST_P(CliMutation, EveryArgumentMutatedIsRefusedInOneLineOrRunsSoundly) {
  const auto mutants = oms::testing::SystematicMutants(GetParam().args);
  ASSERT_GT(mutants.size(), 10u);
  oms::testing::RunMutants(GetParam().args, mutants, 120);
}

INSTANTIATE_TEST_SUITE_P(Commands, CliMutation, ::testing::ValuesIn(oms::testing::MutationBases()),
                         [](const auto& p) { return p.param.name; });

}  // namespace
