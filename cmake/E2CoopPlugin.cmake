# e2coop_add_plugin_manifest(<module target> [TOOL <executable target>])
#
# Writes <module>.e2coop-plugin next to the built module library after every build of it, by
# running e2coop_plugin_manifest on the library: its name, library file name, plugin API version and
# planner types with their descriptions, as the module itself reports them. The e2coop loader finds
# modules through these manifests only (a library without one is never opened by a search) and opens
# a library only when one of its types is needed. Install the manifest next to the library:
#   install(FILES $<TARGET_FILE_DIR:mine>/mine.e2coop-plugin DESTINATION <plugin dir>)
# TOOL defaults to e2coop::plugin_manifest (the installed package) or, in e2coop's own tree,
# e2coop_plugin_manifest.
function(e2coop_add_plugin_manifest target)
  cmake_parse_arguments(M "" "TOOL" "" ${ARGN})
  if(NOT M_TOOL)
    if(TARGET e2coop::plugin_manifest)
      set(M_TOOL e2coop::plugin_manifest)
    else()
      set(M_TOOL e2coop_plugin_manifest)
    endif()
  endif()
  get_target_property(imported ${M_TOOL} IMPORTED)
  if(NOT imported)
    add_dependencies(${target} ${M_TOOL})
  endif()
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND $<TARGET_FILE:${M_TOOL}> $<TARGET_FILE:${target}>
            $<TARGET_FILE_DIR:${target}>/${target}.e2coop-plugin
    COMMENT "Writing the planner module manifest ${target}.e2coop-plugin"
    VERBATIM)
endfunction()
