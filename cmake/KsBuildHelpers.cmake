# Warnings, sanitizers and small helpers shared by every module target.
include_guard(GLOBAL)

# ks_set_warnings(<target>): the house warning set, -Werror when KS_WARNINGS_AS_ERRORS.
function(ks_set_warnings target)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4 $<$<BOOL:${KS_WARNINGS_AS_ERRORS}>:/WX>)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
      $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes>
      $<$<BOOL:${KS_WARNINGS_AS_ERRORS}>:-Werror>)
  endif()
endfunction()

# Sanitizers are applied to every target of this build (not to student code compiled at run time).
if(KS_SANITIZE AND NOT MSVC)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_program(KS_CCACHE ccache)
if(KS_CCACHE AND NOT CMAKE_C_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${KS_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${KS_CCACHE})
endif()
