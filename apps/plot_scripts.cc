#include "avoidlab/apps/plot_scripts.h"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace avoidlab {

void RunPlotScript(const std::string& script,
                   const std::vector<std::string>& arguments) {
  const std::filesystem::path path =
      std::filesystem::path(AVOIDLAB_SOURCE_DIR) / "experiments" / "plots" /
      script;
  if (!std::filesystem::exists(path)) {
    std::cerr << "  plots: " << path.string() << " not found, skipped\n";
    return;
  }
  // Single-quoted for the shell; a quote inside is closed, escaped, reopened.
  auto quote = [](const std::string& s) {
    std::string q(1, '\'');
    for (char c : s) {
      if (c == '\'') {
        q.append("'\\''");
      } else {
        q.push_back(c);
      }
    }
    q.push_back('\'');
    return q;
  };
  std::string command = quote(path.string());
  for (const std::string& a : arguments) {
    command.push_back(' ');
    command.append(quote(a));
  }
  std::cout.flush();
  if (std::system(command.c_str()) != 0) {
    std::cerr << "  plots: " << command << " failed (see above)\n";
  }
}

}  // namespace avoidlab
