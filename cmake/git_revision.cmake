# Run at every build (target armtune_git_revision, CMakeLists.txt): writes OUT, the definition of
# armtune::git_revision(), from the source tree's HEAD, with "-dirty" when tracked files differ
# from it. The file is rewritten only when the revision changed, so an unchanged tree recompiles
# nothing and a new commit recompiles one file. "unknown" outside a git checkout.
# describe refreshes the index first, so a file that was only touched does not count as a change;
# --exclude='*' keeps tags out of the name (always the hash).
execute_process(COMMAND git describe --always --dirty --abbrev=12 --exclude=* WORKING_DIRECTORY ${SRC}
  OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
if(failed OR NOT rev)
  set(rev "unknown")
endif()
set(text "// Generated at build time by cmake/git_revision.cmake.\n#include \"armtune/version.hpp\"\n\nnamespace armtune {\n\nconst char* git_revision() { return \"${rev}\"; }\n\n}  // namespace armtune\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
