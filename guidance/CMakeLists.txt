add_library(avoidlab_guidance collision_cone.cc guidance_law.cc guidance.cc
            moving_object_aim.cc prerun_weave.cc uncertainty_inflation.cc)
add_library(avoidlab::guidance ALIAS avoidlab_guidance)
target_link_libraries(avoidlab_guidance PUBLIC avoidlab::plant
                      PRIVATE $<BUILD_INTERFACE:avoidlab_warnings>)
