#pragma once

// `--plots`: runs a script of experiments/plots on a command's outputs.
// The scripts start with Debian's /usr/bin/python3, where
// python3-matplotlib lives; without matplotlib they say so and make
// nothing. A plot that fails never fails the command.

#include <string>
#include <vector>

namespace avoidlab {

void RunPlotScript(const std::string& script,
                   const std::vector<std::string>& arguments);

}  // namespace avoidlab
