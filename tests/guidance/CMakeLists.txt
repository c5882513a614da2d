avoidlab_test(test_guidance
  SOURCES collision_cone_test.cc guidance_law_test.cc guidance_test.cc
          moving_object_guidance_test.cc prerun_weave_test.cc
          uncertainty_inflation_test.cc
  LIBS avoidlab::guidance)
