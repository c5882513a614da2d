add_library(avoidlab_tuning
  parameter_space.cc objective.cc nlopt_search.cc halton.cc journal.cc
  search.cc tpe_sampler.cc race.cc pareto_front.cc candidate.cc tuning_scenario.cc
  tuning_plan.cc
  tuning_report.cc tuning_phases.cc tuning_study.cc)
add_library(avoidlab::tuning ALIAS avoidlab_tuning)
target_link_libraries(avoidlab_tuning
  PUBLIC avoidlab::study avoidlab::stats nlohmann_json::nlohmann_json
  PRIVATE NLopt::nlopt Boost::headers fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
