#pragma once

// The files the command line uses at run time besides its config: the plot
// scripts of experiments/plots. They are found, first match wins, in
//   $AVOIDLAB_DATA_DIR/plots,
//   <the program's directory>/../share/avoidlab/plots (an installed prefix,
//   moved or not; the build tree has the same layout),
//   the directory a program gave RunCommandLine (CommandLineOptions),
//   the data directory of the installed package the program was built
//   against (SetPackageDataDirectory, called by the package's CMake config).

#include <filesystem>
#include <optional>
#include <string>

namespace avoidlab {

void SetDataDirectoryFallback(std::string directory);

// The plot script `name`, or nullopt with the places looked in.
std::optional<std::filesystem::path> FindPlotScript(const std::string& name,
                                                    std::string* searched);

}  // namespace avoidlab
