# libtorch's headers are most of the build: every unit that includes torch/torch.h spends
# most of its compile time parsing them. With FFR_PCH (GCC), ffr_torch_pch precompiles
# torch/torch.h once and every target whose units include it reuses that one copy
# (docs/benchmarks.md, "Build"). GCC checks that a precompiled header fits the unit that
# uses it, and -Winvalid-pch (with -Werror) turns a misfit into an error instead of a slow
# build. So every target that reuses it is compiled as ffr_torch_pch is: with -fPIC (the
# Python binding links the static libraries into a shared object; PIC code links into
# executables too). Only targets whose units nearly all include libtorch reuse it: loading
# the 600 MB header costs a unit that does not need it more than it saves.
option(FFR_PCH "Precompile libtorch's header once for every target that includes it (GCC)" ON)
set(FFR_TORCH_PCH OFF)
if(FFR_PCH AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(FFR_TORCH_PCH ON)
  add_library(ffr_torch_pch OBJECT ${CMAKE_CURRENT_LIST_DIR}/torch_pch.cpp)
  target_link_libraries(ffr_torch_pch PRIVATE ${TORCH_LIBRARIES})
  target_precompile_headers(ffr_torch_pch PRIVATE <torch/torch.h>)
  target_compile_options(ffr_torch_pch PRIVATE -fPIC)
  # -Wpedantic changes what GCC predefines (__cpp_runtime_arrays), so the warnings match too.
  ffr_project_target(ffr_torch_pch)
endif()

# Makes `target`'s units start from the precompiled torch/torch.h (nothing without FFR_PCH).
function(ffr_use_torch_pch target)
  if(FFR_TORCH_PCH)
    target_precompile_headers(${target} REUSE_FROM ffr_torch_pch)
    target_compile_options(${target} PRIVATE -fPIC)
  endif()
endfunction()
