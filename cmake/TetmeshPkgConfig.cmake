# tetmesh_pkgconfig_dirs(PREFIX): sets PREFIX_PREFIX, PREFIX_LIBDIR and PREFIX_INCLUDEDIR for a
# .pc.in template. With relative install dirs the prefix is found from the .pc file's own
# folder (${pcfiledir}), so a tree installed with --prefix DIR (or moved later) still finds
# itself; absolute LIBDIR/INCLUDEDIR stay absolute.
include(GNUInstallDirs)
function(tetmesh_pkgconfig_dirs out)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(prefix "${CMAKE_INSTALL_PREFIX}")
    set(libdir "${CMAKE_INSTALL_LIBDIR}")
  else()
    file(RELATIVE_PATH up "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
    string(REGEX REPLACE "/$" "" up "${up}")
    set(prefix "\${pcfiledir}/${up}")
    set(libdir "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  endif()
  if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
    set(includedir "${CMAKE_INSTALL_INCLUDEDIR}")
  else()
    set(includedir "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
  endif()
  set(${out}_PREFIX "${prefix}" PARENT_SCOPE)
  set(${out}_LIBDIR "${libdir}" PARENT_SCOPE)
  set(${out}_INCLUDEDIR "${includedir}" PARENT_SCOPE)
endfunction()
