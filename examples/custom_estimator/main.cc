// avoidlab-pl: the avoidlab command line with the pseudo-linear estimator
// registered beside the built-in ones. Every subcommand works with it:
//   avoidlab-pl mc --estimator pseudo_linear --runs 100 --out DIR
//   avoidlab-pl compare --config compare.toml --out DIR

#include <avoidlab/cli/command_line.h>

#include "pseudo_linear_registration.h"

int main(int argc, char** argv) {
  return avoidlab::RunCommandLine(
      argc, argv, {.estimators = {pseudo_linear::PseudoLinearRegistration()}});
}
