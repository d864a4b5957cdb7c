pybind11_add_module(_core MODULE
  module.cpp
  export_particles.cpp
  export_walls.cpp
  export_links.cpp
  export_run.cpp
  export_models.cpp
  export_io.cpp
  export_build.cpp
)
target_link_libraries(_core PRIVATE gbm_core)
install(TARGETS _core LIBRARY DESTINATION gbmpp)

# The commit the module is built from, for every result's run record (gbmpp.engine.source_commit).
# Configure runs on every `pip install`, so it is the commit of that install; "-dirty" marks a
# tree with uncommitted changes; "unknown" a tree without git (e.g. an sdist).
set(GBM_SOURCE_COMMIT "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(
    COMMAND ${GIT_EXECUTABLE} -C ${CMAKE_SOURCE_DIR} describe --always --dirty --abbrev=40
            --match=no-tag-matches-this
    OUTPUT_VARIABLE _gbm_commit
    RESULT_VARIABLE _gbm_git_rc
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_gbm_git_rc EQUAL 0 AND _gbm_commit)
    set(GBM_SOURCE_COMMIT "${_gbm_commit}")
  endif()
endif()
set_source_files_properties(export_build.cpp PROPERTIES COMPILE_DEFINITIONS
                            "GBM_SOURCE_COMMIT=\"${GBM_SOURCE_COMMIT}\"")
