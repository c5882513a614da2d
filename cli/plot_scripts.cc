#include "avoidlab/cli/plot_scripts.h"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "avoidlab/cli/data_files.h"

namespace avoidlab {

void RunPlotScript(const std::string& script,
                   const std::vector<std::string>& arguments) {
  std::string searched;
  const std::optional<std::filesystem::path> found =
      FindPlotScript(script, &searched);
  if (!found) {
    std::cerr << "  plots: " << script << " not found (looked in " << searched
              << "; set AVOIDLAB_DATA_DIR to the folder holding plots/), "
                 "skipped\n";
    return;
  }
  const std::filesystem::path& path = *found;
  // The scripts start with #!/usr/bin/python3 (Debian's, with matplotlib).
  if (!std::filesystem::exists("/usr/bin/python3")) {
    std::cerr << "  plots: " << script
              << " needs /usr/bin/python3 and python3-matplotlib (apt-get "
                 "install python3-matplotlib), skipped\n";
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
