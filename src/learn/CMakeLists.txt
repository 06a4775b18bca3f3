# Learning (libtorch): the PPO core and one small file per algorithm.
file(GLOB learn_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ffr_learn STATIC ${learn_sources})
target_link_libraries(ffr_learn PUBLIC ffr_env ffr_deploy ${TORCH_LIBRARIES} PRIVATE ${CMAKE_DL_LIBS})
ffr_project_target(ffr_learn)
ffr_use_torch_pch(ffr_learn)
# vector_tanh calls glibc's vector math library on x86-64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_link_libraries(ffr_learn PRIVATE mvec)
endif()
# clang 14 (the fuzz build) compiles libtorch 1.13's headers as C++20 only when c10::IValue
# is complete before c10/List.h instantiates std::vector<IValue>.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_compile_options(ffr_learn PUBLIC -include ATen/core/ivalue.h)
endif()
