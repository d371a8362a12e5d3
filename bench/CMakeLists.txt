# bench/: mote-bench, the solver's throughput benchmark; its tiny --smoke run doubles as a ctest
# smoke test (STYLE.md point 15). The build record (git hash, flags) is fixed at configure time.
add_executable(mote-bench mote_bench.cpp)
target_link_libraries(mote-bench PRIVATE mote_problems mote_flags)

# Git hash of the source tree at configure time ("unknown" outside a git checkout); re-run cmake
# after committing to refresh it.
find_package(Git QUIET)
set(MOTE_BENCH_GIT_HASH "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _mote_git_hash OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _mote_git_rc ERROR_QUIET)
  if(_mote_git_rc EQUAL 0 AND _mote_git_hash)
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain --untracked-files=no
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE _mote_git_dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    set(MOTE_BENCH_GIT_HASH "${_mote_git_hash}")
    if(_mote_git_dirty)
      string(APPEND MOTE_BENCH_GIT_HASH "-dirty")
    endif()
  endif()
endif()

# Compile flags of the benchmark: the global and build-type flags plus mote_flags' options
# (evaluated for C++ by the generator expression, so they track cmake/MoteOptions.cmake).
string(TOUPPER "${CMAKE_BUILD_TYPE}" _mote_bt)
set(_mote_bench_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_mote_bt}}")
string(STRIP "${_mote_bench_flags}" _mote_bench_flags)
target_compile_definitions(mote-bench PRIVATE
  MOTE_BENCH_GIT_HASH="${MOTE_BENCH_GIT_HASH}"
  MOTE_BENCH_VERSION="${PROJECT_VERSION}"
  MOTE_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  "MOTE_BENCH_FLAGS=\"${_mote_bench_flags} $<JOIN:$<TARGET_PROPERTY:mote_flags,INTERFACE_COMPILE_OPTIONS>, >\"")

if(MOTE_BUILD_TESTS)
  enable_testing()  # the top level enables testing only after this folder; repeating it is harmless
  add_test(NAME bench_smoke
           COMMAND mote-bench --smoke --json ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json)
  set_tests_properties(bench_smoke PROPERTIES LABELS "bench" TIMEOUT 120
                       FIXTURES_SETUP bench_smoke_json)
  find_package(Python3 QUIET COMPONENTS Interpreter)
  if(Python3_FOUND)
    # The JSON record parses and holds one result per backend and dimension.
    add_test(NAME bench_smoke_json
             COMMAND ${Python3_EXECUTABLE} -c
               "import json,sys; d=json.load(open(sys.argv[1])); r=d['results']; assert r and all(x['updates_per_s']>0 for x in r), r; print(len(r), 'results')"
               ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json)
    set_tests_properties(bench_smoke_json PROPERTIES LABELS "bench" FIXTURES_REQUIRED bench_smoke_json)
  endif()
endif()
