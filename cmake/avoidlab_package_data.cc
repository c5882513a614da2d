// Compiled into every target that links avoidlab::cli through the installed
// package (avoidlabConfig.cmake adds it, with AVOIDLAB_PACKAGE_DATA_DIR set
// to the package's avoidlab_DATA_DIR): the command line of a plug-in's own
// tool finds the plot scripts of the package it was built against.

#include <avoidlab/cli/command_line.h>

namespace {

[[maybe_unused]] const bool kPackageDataDirectorySet = [] {
  avoidlab::SetPackageDataDirectory(AVOIDLAB_PACKAGE_DATA_DIR);
  return true;
}();

}  // namespace
