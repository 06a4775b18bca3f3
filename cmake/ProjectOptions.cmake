# Warning policy for project targets only; third-party headers come in as SYSTEM.
function(ffr_project_target target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(FFR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
