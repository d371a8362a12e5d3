# Run at build time (cmake -P) by bench/CMakeLists.txt: writes OUT, a header defining
# MOTE_BENCH_GIT_HASH as the short hash of SRC's HEAD, with "-dirty" when tracked files differ from
# it, or "unknown" outside a git checkout. The file is rewritten only when the value changes.
set(hash "unknown")
if(GIT)
  execute_process(COMMAND ${GIT} rev-parse --short HEAD WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE h OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc ERROR_QUIET)
  if(rc EQUAL 0 AND h)
    set(hash "${h}")
    execute_process(COMMAND ${GIT} status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
                    OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(dirty)
      string(APPEND hash "-dirty")
    endif()
  endif()
endif()
set(text "#define MOTE_BENCH_GIT_HASH \"${hash}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE "${OUT}" "${text}")
endif()
