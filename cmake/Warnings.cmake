# Strict warnings for the project's own targets (never for generated code).
function(graphprox_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor)
  if(GRAPHPROX_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(GRAPHPROX_SANITIZE)
    # GCC 12 reports false maybe-uninitialized warnings inside libstdc++'s
    # <regex> when ASan instruments it; the Release build keeps the warning.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()

if(GRAPHPROX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
