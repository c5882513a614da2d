// Registers what $AVOIDLAB_COLLISION names: "name" (cartesian_ekf again) or
// "section" (a section called q_range), then runs the command line, which
// must refuse it with exit status 2.

#include <avoidlab/cli/command_line.h>
#include <avoidlab/estimators/cartesian_ekf_options.h>

#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  const char* what = std::getenv("AVOIDLAB_COLLISION");
  const bool section = what && std::string(what) == "section";
  avoidlab::EstimatorRegistration e{
      .name = section ? "my_filter" : "cartesian_ekf",
      .description = "a second registration",
      .make = [](const avoidlab::EstimatorBeliefs&,
                 const avoidlab::EstimatorSections&)
          -> std::unique_ptr<avoidlab::Estimator> { return nullptr; },
  };
  if (section) {
    e.sections.push_back(
        avoidlab::MakeOptionsSection<avoidlab::CartesianEkfOptions>(
            "q_range", "collides with estimator.q_range"));
  }
  return avoidlab::RunCommandLine(argc, argv, {.estimators = {e}});
}
