# Writes the build id header at build time (not configure time), so it names
# the commit that was built: run by the build_info target before every build
# of molecube_common; the header is rewritten only when the id changes, so
# an unchanged commit rebuilds nothing. Inputs: SOURCE_DIR, VERSION, INPUT, OUTPUT.
execute_process(COMMAND git rev-parse --short HEAD
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                RESULT_VARIABLE failed)
if(failed OR NOT commit)
  set(commit "unknown")
else()
  # Uncommitted changes to tracked files: say so, the commit alone would lie.
  execute_process(COMMAND git diff --quiet HEAD --
                  WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE dirty ERROR_QUIET)
  if(dirty)
    set(commit "${commit}-dirty")
  endif()
endif()
set(MOLECUBE_BUILD_ID "${VERSION}+${commit}")
configure_file(${INPUT} ${OUTPUT} @ONLY)
