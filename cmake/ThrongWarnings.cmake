# throng_set_warnings(target): the project's warning level for its own code.
function(throng_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  if(THRONG_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
