# One program per folder: stages/<name>/*.cpp -> build/bin/gouge-<name>.
file(GLOB GOUGE_STAGE_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${GOUGE_STAGE_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(name ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(sources)
      add_executable(gouge-${name} ${sources})
      target_link_libraries(gouge-${name} PRIVATE gouge_common)
    endif()
  endif()
endforeach()

# gouge-sweep (Python 3, stages/sweep): the launcher into bin/, its package and the stages'
# section list (pipeline/stage-sections.mk, shared with the Makefile) into share/gouge/.
# configure_file reruns on an edit of any of them.
file(GLOB GOUGE_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/gouge_sweep/*.py)
foreach(src ${GOUGE_SWEEP_SOURCES})
  get_filename_component(name ${src} NAME)
  configure_file(${src} ${CMAKE_BINARY_DIR}/share/gouge/python/gouge_sweep/${name} COPYONLY)
endforeach()
configure_file(sweep/gouge-sweep ${CMAKE_BINARY_DIR}/bin/gouge-sweep COPYONLY)
configure_file(${CMAKE_SOURCE_DIR}/pipeline/stage-sections.mk
               ${CMAKE_BINARY_DIR}/share/gouge/stage-sections.mk COPYONLY)
