# Studies: Monte Carlo over runs on threads (or an installed executor: MPI
# ranks), the study directory and its files, summaries, the memory
# preflight, the paper's studies, progress and stop signals.
add_library(avoidlab_study monte_carlo.cc study.cc summary.cc
                           study_directory.cc manifest.cc atomic_files.cc
                           output_files.cc study_report.cc reproduction.cc
                           replay_study.cc
                           memory_preflight.cc progress_line.cc stop_signal.cc)
add_library(avoidlab::study ALIAS avoidlab_study)
target_link_libraries(avoidlab_study
  PUBLIC avoidlab::episode avoidlab::metrics avoidlab::record avoidlab::stats
         avoidlab::config nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
# Build and version information for manifest.json.
set_source_files_properties(manifest.cc PROPERTIES COMPILE_DEFINITIONS
  "AVOIDLAB_GIT_HASH=\"${AVOIDLAB_GIT_HASH}\";AVOIDLAB_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";AVOIDLAB_VERSION=\"${PROJECT_VERSION}\"")
