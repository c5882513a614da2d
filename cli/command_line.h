#pragma once

// The avoidlab command line as a library function, for programs that bring
// estimators of their own (docs/estimators.md, Adding an estimator): their
// main registers them here and every subcommand (run, mc, reproduce, tune,
// compare, replay, config, estimators; under mpirun too) flies them like
// the built-in ones and writes the same outputs.
//
//   int main(int argc, char** argv) {
//     return avoidlab::RunCommandLine(argc, argv,
//                                     {.estimators =
//                                     {MyFilterRegistration()}});
//   }

#include <string>
#include <vector>

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab {

struct CommandLineOptions {
  // Registered before the command line is read; a registration the
  // registry refuses (a taken name, a colliding section) is reported and
  // the program exits with status 2 without running anything.
  std::vector<EstimatorRegistration> estimators = {};
  // Where the plot scripts are (DIR/plots/*.py) when neither
  // $AVOIDLAB_DATA_DIR nor the installed layout next to the program
  // (../share/avoidlab) has them. A program built against the installed
  // package needs none: the package's own data directory comes next
  // (SetPackageDataDirectory).
  std::string data_directory = {};
};

// Exit status: 0 done, 1 failed, 2 bad input (nothing written),
// 130 interrupted (docs/cli.md).
int RunCommandLine(int argc, char** argv,
                   const CommandLineOptions& options = {});

// The data directory of the installed package a program was built against,
// the last place RunCommandLine looks for the plot scripts. Programs need
// not call it: find_package(avoidlab) compiles a call with the package's
// avoidlab_DATA_DIR into every target that links avoidlab::cli.
void SetPackageDataDirectory(std::string directory);

// "avoidlab 0.1.0 (git ..., Release build)" and the registered estimators:
// what `avoidlab --version` prints.
std::string VersionText();

}  // namespace avoidlab
