// A seeded sample of the command-line mutants (tests/cli/cli_mutation.h), 2–3 mutations each, for every
// subcommand: the sanitizer pass's share of cli_mutation_slow_test.cc.
#include "cli/cli_mutation_bases.h"

namespace {

using oms::testing::MutationBase;

class CliMutationSample : public ::testing::TestWithParam<MutationBase> {};

TEST_P(CliMutationSample, RandomMutantsAreRefusedInOneLineOrRunSoundly) {
  const MutationBase& base = GetParam();
  const auto mutants = oms::testing::RandomMutants(base.args, base.simulates ? 6 : 16,
                                                   std::hash<std::string>{}(base.name));
  oms::testing::RunMutants(base.args, mutants, 300);
}

INSTANTIATE_TEST_SUITE_P(Commands, CliMutationSample, ::testing::ValuesIn(oms::testing::MutationBases()),
                         [](const auto& p) { return p.param.name; });

}  // namespace
