# The centralised reference planner (SPEC §9): ordering, OMPL paths, scheduling, NLopt
# refinement and the tracking controller. OMPL and NLopt only; never libtorch.
file(GLOB plan_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ffr_plan STATIC ${plan_sources})
# OMPL 1.5.2 exports no imported target, only these variables; SYSTEM keeps its (and
# Eigen's) warnings out of the -Werror build.
target_include_directories(ffr_plan SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(ffr_plan PUBLIC ffr_env ${OMPL_LIBRARIES} PRIVATE NLopt::nlopt)
ffr_project_target(ffr_plan)
