avoidlab_test(test_tuning
  SOURCES parameter_space_test.cc objective_test.cc search_test.cc
          journal_test.cc tuning_plan_test.cc
          candidate_test.cc tuning_study_test.cc race_test.cc
          pareto_front_test.cc tuning_scenario_test.cc tpe_sampler_test.cc
  LIBS avoidlab::tuning)
target_compile_definitions(test_tuning PRIVATE
                           AVOIDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
