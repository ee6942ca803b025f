# asv_register_nodelet_plugins([XML <file>])
#
# Registers the nodelet plugin description of the calling package so that `nodelet load` finds it
# on both ROS 1 flavours the stack supports:
#  - Noetic's classic pluginlib reads <export><nodelet plugin="${prefix}/nodelet_plugins.xml"/> from
#    package.xml and wants <library path="lib/lib<name>">. The XML in the source tree is written in
#    that form, so nothing else is needed there.
#  - Debian 12's nodelet links ROS 2's pluginlib, which ignores the package.xml export and looks in
#    the ament resource index instead, and wants the bare library name. For it this function writes
#    the index entries, a copy of package.xml and a rewritten XML into the devel space and installs
#    the same files into the install space.
# The flavour is detected once (pluginlib indexed in an ament prefix => ament); ASV_PLUGINLIB_FLAVOR
# (classic|ament) overrides the detection.
if(NOT ASV_PLUGINLIB_FLAVOR)
  find_file(_asv_pluginlib_ament_marker share/ament_index/resource_index/packages/pluginlib
    PATHS /usr ${CMAKE_PREFIX_PATH} NO_DEFAULT_PATH)
  if(_asv_pluginlib_ament_marker)
    set(ASV_PLUGINLIB_FLAVOR ament CACHE STRING "pluginlib flavour: classic (Noetic) or ament (Debian 12)")
  else()
    set(ASV_PLUGINLIB_FLAVOR classic CACHE STRING "pluginlib flavour: classic (Noetic) or ament (Debian 12)")
  endif()
  message(STATUS "asv_common: nodelet plugins registered for the ${ASV_PLUGINLIB_FLAVOR} pluginlib")
endif()

function(asv_register_nodelet_plugins)
  cmake_parse_arguments(ARG "" "XML" "" ${ARGN})
  if(NOT ARG_XML)
    set(ARG_XML nodelet_plugins.xml)
  endif()
  set(_xml_src ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_XML})
  if(NOT EXISTS ${_xml_src})
    message(FATAL_ERROR "asv_register_nodelet_plugins: ${_xml_src} does not exist")
  endif()
  get_filename_component(_xml_name ${ARG_XML} NAME)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_xml_src})
  install(FILES ${_xml_src} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

  if(ASV_PLUGINLIB_FLAVOR STREQUAL "ament")
    file(READ ${_xml_src} _xml)
    string(REGEX REPLACE "path=\"lib/lib([^\"]+)\"" "path=\"\\1\"" _xml "${_xml}")
    set(_gen ${CMAKE_CURRENT_BINARY_DIR}/asv_ament)
    file(WRITE ${_gen}/${_xml_name} "${_xml}")
    file(WRITE ${_gen}/index_plugin "share/${PROJECT_NAME}/${_xml_name}")
    file(WRITE ${_gen}/index_package "")
    set(_index share/ament_index/resource_index)
    foreach(_prefix_kind devel install)
      if(_prefix_kind STREQUAL "devel")
        set(_p ${CATKIN_DEVEL_PREFIX})
        configure_file(${_gen}/${_xml_name} ${_p}/share/${PROJECT_NAME}/${_xml_name} COPYONLY)
        configure_file(${CMAKE_CURRENT_SOURCE_DIR}/package.xml ${_p}/share/${PROJECT_NAME}/package.xml COPYONLY)
        configure_file(${_gen}/index_plugin ${_p}/${_index}/nodelet__pluginlib__plugin/${PROJECT_NAME} COPYONLY)
        configure_file(${_gen}/index_package ${_p}/${_index}/packages/${PROJECT_NAME} COPYONLY)
      else()
        # The classic XML installed above is replaced by the rewritten one for this flavour.
        install(FILES ${_gen}/${_xml_name} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
        install(FILES ${_gen}/index_plugin DESTINATION ${_index}/nodelet__pluginlib__plugin
          RENAME ${PROJECT_NAME})
        install(FILES ${_gen}/index_package DESTINATION ${_index}/packages RENAME ${PROJECT_NAME})
      endif()
    endforeach()
  endif()
endfunction()
