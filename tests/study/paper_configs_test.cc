// experiments/paper/*.toml are the configs of Tables 2-4; they must give the
// same resolved config as the built-in reproduction of each table.

#include <gtest/gtest.h>

#include "avoidlab/config/config_io.h"
#include "avoidlab/study/paper_studies.h"

#ifndef AVOIDLAB_SOURCE_DIR
#error "AVOIDLAB_SOURCE_DIR must be defined"
#endif

namespace avoidlab {
namespace {

TEST(PaperConfigs, FilesMatchTheBuiltInStudies) {
  for (const PaperStudy& study : kPaperStudies) {
    const std::string path = std::string(AVOIDLAB_SOURCE_DIR) +
                             "/experiments/paper/" + std::string(study.id) +
                             ".toml";
    Config from_file;
    const Status s = ApplyTomlFile(path, from_file);
    ASSERT_TRUE(s.ok()) << s.reason();
    ASSERT_TRUE(from_file.Validate().ok());
    EXPECT_EQ(DumpConfigToml(from_file),
              DumpConfigToml(PaperStudyConfig(Config{}, study)))
        << path;
  }
}

}  // namespace
}  // namespace avoidlab
