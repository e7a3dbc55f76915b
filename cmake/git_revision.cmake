# Writes the build's version header with the source tree's revision now (git describe --always
# --dirty), at every build: the header changes, and the metadata is recompiled, only when the
# revision does. Run by the pendular_revision target with SOURCE_DIR, INPUT, OUTPUT, and the
# configure-time values PROJECT_VERSION, CMAKE_CXX_COMPILER_ID, CMAKE_CXX_COMPILER_VERSION.
execute_process(COMMAND git describe --always --dirty
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE PENDULAR_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT PENDULAR_GIT_REVISION)
  set(PENDULAR_GIT_REVISION "unknown")
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)
