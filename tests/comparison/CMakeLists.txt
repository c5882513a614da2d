avoidlab_test(test_comparison
  SOURCES compare_plan_test.cc compare_report_test.cc tune_variants_test.cc
          declared_tables_test.cc
  LIBS avoidlab::comparison)
target_compile_definitions(test_comparison PRIVATE
                           AVOIDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
