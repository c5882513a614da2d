#include "avoidlab/record/record_visitor.h"

#include <fmt/format.h>

namespace avoidlab {
namespace {

// The text of one placeholder for element `index` of a group of `size`.
std::string PlaceholderText(RecordGroup group, std::string_view placeholder,
                            int index, int size) {
  switch (group) {
    case RecordGroup::kObject: {
      const bool destination = index == size - 1;
      if (placeholder == "object") {
        return destination ? std::string("destination")
                           : fmt::format("obstacle{}", index + 1);
      }
      return destination ? std::string("dest") : fmt::format("ob{}", index + 1);
    }
    case RecordGroup::kComponent:
      return std::to_string(index);
    default:
      return std::to_string(index + 1);
  }
}

// The placeholders each group fills.
bool Fills(RecordGroup group, std::string_view placeholder) {
  switch (group) {
    case RecordGroup::kObstacle:
      return placeholder == "i";
    case RecordGroup::kObject:
      return placeholder == "object" || placeholder == "o";
    case RecordGroup::kBand:
      return placeholder == "b";
    case RecordGroup::kSigma:
      return placeholder == "k";
    case RecordGroup::kComponent:
      return placeholder == "c";
  }
  return false;
}

}  // namespace

std::string ColumnNamer::Expand(std::string_view pattern) const {
  std::string out;
  while (!pattern.empty()) {
    const std::size_t open = pattern.find('{');
    const std::size_t close =
        open == std::string_view::npos ? open : pattern.find('}', open);
    if (close == std::string_view::npos) {
      out += pattern;
      break;
    }
    out += pattern.substr(0, open);
    const std::string_view placeholder =
        pattern.substr(open + 1, close - open - 1);
    bool filled = false;
    for (auto it = scopes_.rbegin(); it != scopes_.rend() && !filled; ++it) {
      if (Fills(it->group, placeholder)) {
        out += PlaceholderText(it->group, placeholder, it->index, it->size);
        filled = true;
      }
    }
    if (!filled) out += pattern.substr(open, close - open + 1);
    pattern.remove_prefix(close + 1);
  }
  return out;
}

void ColumnWalker::Group(RecordGroup group, std::size_t size,
                         const std::function<void(std::size_t)>& resize,
                         const std::function<void(int)>& element) {
  if (resize) {
    if (const long long n = GroupSize(group); n >= 0) {
      size = static_cast<std::size_t>(n);
      resize(size);
    }
  }
  for (std::size_t j = 0; j < size; ++j) {
    namer_.Enter(group, static_cast<int>(j), static_cast<int>(size));
    element(static_cast<int>(j));
    namer_.Leave();
  }
}

}  // namespace avoidlab
