# Configures the project afresh in DIR with one more OPTION (a -D argument) and checks the verdict: with EXPECT,
# the configure must fail with a message matching it; without, it must succeed. Configure only, no build.
# cmake -DSOURCE=... -DDIR=... -DGENERATOR=... -DCOMPILER=... -DOPTION=... [-DEXPECT=regex] -P configure_with.cmake
file(REMOVE_RECURSE "${DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE}" -B "${DIR}" -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${COMPILER}"
                        -DJANSSEN_BUILD_TESTS=OFF -DJANSSEN_BUILD_BENCHMARKS=OFF -DJANSSEN_BUILD_FIT=OFF "${OPTION}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
file(REMOVE_RECURSE "${DIR}")
string(REGEX REPLACE "[ \n]+" " " flat "${out}")  # CMake wraps its messages: match across the line breaks
if(DEFINED EXPECT)
  if(rc EQUAL 0)
    message(FATAL_ERROR "configuring with ${OPTION} succeeded; expected it refused with '${EXPECT}'")
  endif()
  if(NOT flat MATCHES "${EXPECT}")
    message(FATAL_ERROR "configuring with ${OPTION} failed without '${EXPECT}':\n${out}")
  endif()
  message(STATUS "configuring with ${OPTION} is refused: ${EXPECT}")
elseif(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring with ${OPTION} failed:\n${out}")
else()
  message(STATUS "configuring with ${OPTION} succeeds")
endif()
