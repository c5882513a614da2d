// avoidlab: the command line of the framework (docs/cli.md), with the
// built-in estimators.

#include "avoidlab/cli/command_line.h"

int main(int argc, char** argv) { return avoidlab::RunCommandLine(argc, argv); }
