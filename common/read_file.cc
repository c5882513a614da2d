#include "avoidlab/common/read_file.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

namespace avoidlab {

Status ReadWholeFile(const std::filesystem::path& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(fmt::format("cannot read {}", path.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  text = buffer.str();
  return Status::Ok();
}

}  // namespace avoidlab
