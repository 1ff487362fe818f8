# What a user installs: the programs, their data under share/tankside, the desktop entry,
# icons, manual pages and bash completion, packed as a Debian package by CPack
# (`cmake --build --preset release --target package`; see README, "Installing").

include(GNUInstallDirs)

# Data the programs find under PREFIX/share/tankside (model/bundled_resources.h).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/scenarios ${PROJECT_SOURCE_DIR}/resources/presets
        DESTINATION ${CMAKE_INSTALL_DATADIR}/tankside)
install(FILES ${PROJECT_SOURCE_DIR}/resources/tankside.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/mime/tankside.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/tankside.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES ${PROJECT_SOURCE_DIR}/resources/completion/tankside-cli
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)

set(_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_extras)

# Icons in the sizes desktops ask for, drawn from the one SVG.
find_program(TANKSIDE_RSVG_CONVERT rsvg-convert)
if(TANKSIDE_RSVG_CONVERT)
  foreach(size 16 24 32 48 64 128 256)
    set(_png ${_generated}/icons/${size}x${size}/tankside.png)
    add_custom_command(OUTPUT ${_png}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_generated}/icons/${size}x${size}
      COMMAND ${TANKSIDE_RSVG_CONVERT} -w ${size} -h ${size} -o ${_png} ${PROJECT_SOURCE_DIR}/resources/icons/tankside.svg
      DEPENDS ${PROJECT_SOURCE_DIR}/resources/icons/tankside.svg
      COMMENT "Icon ${size}x${size}" VERBATIM)
    list(APPEND _extras ${_png})
    install(FILES ${_png} DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps)
  endforeach()
else()
  message(WARNING "rsvg-convert not found (Debian: librsvg2-bin): the package gets the SVG icon only")
endif()

# Manual pages written from each program's own --help.
find_program(TANKSIDE_HELP2MAN help2man)
if(TANKSIDE_HELP2MAN)
  set(_man_cli ${_generated}/man/tankside-cli.1.gz)
  add_custom_command(OUTPUT ${_man_cli}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_generated}/man
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/man-page.sh $<TARGET_FILE:tankside-cli>
            "headless tools of the Tankside station" ${_man_cli}
    DEPENDS tankside-cli ${CMAKE_CURRENT_SOURCE_DIR}/man-page.sh
    COMMENT "Manual page tankside-cli(1)" VERBATIM)
  list(APPEND _extras ${_man_cli})
  install(FILES ${_man_cli} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  if(TARGET tankside)
    set(_man_station ${_generated}/man/tankside.1.gz)
    add_custom_command(OUTPUT ${_man_station}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_generated}/man
      COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY QT_QPA_PLATFORM=offscreen
              bash ${CMAKE_CURRENT_SOURCE_DIR}/man-page.sh $<TARGET_FILE:tankside>
              "operator station for vision-based underwater vehicles" ${_man_station}
      DEPENDS tankside ${CMAKE_CURRENT_SOURCE_DIR}/man-page.sh
      COMMENT "Manual page tankside(1)" VERBATIM)
    list(APPEND _extras ${_man_station})
    install(FILES ${_man_station} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endif()
else()
  message(WARNING "help2man not found (Debian: help2man): the package gets no manual pages")
endif()

# A short simulated mission (20 s, small cameras at 10 Hz: a few MB), made by the simulator
# at build time rather than kept in the repository.
set(_sample ${_generated}/samples/paper-room-sample.mcap)
add_custom_command(OUTPUT ${_sample}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_generated}/samples
  COMMAND $<TARGET_FILE:tankside-cli> sim --scenario paper-room --duration 20 --seed 1
          --params ${PROJECT_SOURCE_DIR}/resources/presets/small-cameras.yaml
          --set sim.forward.rate_hz=10 --set sim.downward.rate_hz=10 --out ${_sample} > ${_generated}/samples/sim.json
  DEPENDS tankside-cli ${PROJECT_SOURCE_DIR}/resources/presets/small-cameras.yaml
          ${PROJECT_SOURCE_DIR}/resources/scenarios/paper-room.yaml
  COMMENT "Sample mission log (simulated)")
list(APPEND _extras ${_sample})
install(FILES ${_sample} DESTINATION ${CMAKE_INSTALL_DATADIR}/tankside/samples)

# Debian wants the licence as copyright and a changelog in the package's doc directory
# (a native package: Tankside's own releases are its versions).
set(_doc ${_generated}/doc)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/debian/copyright.in ${_doc}/copyright @ONLY)
set(_changelog ${_generated}/doc/changelog.gz)
add_custom_command(OUTPUT ${_changelog}
  COMMAND gzip -9 -n -c ${CMAKE_CURRENT_SOURCE_DIR}/debian/changelog > ${_changelog}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/debian/changelog VERBATIM)
list(APPEND _extras ${_changelog})
install(FILES ${_doc}/copyright ${_changelog} DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/tankside)

add_custom_target(tankside_package_extras ALL DEPENDS ${_extras})

# The Debian package.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tankside)
set(CPACK_PACKAGE_VENDOR "The Tankside authors")
set(TANKSIDE_PACKAGE_MAINTAINER "The Tankside authors <maintainers@tankside.example>" CACHE STRING
    "Maintainer field of the Debian package")
set(CPACK_PACKAGE_CONTACT "${TANKSIDE_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "operator station for vision-based underwater vehicles")
# CPack puts the summary on the first line; these are the lines of the long description.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
 "Tankside is the desktop station for a small underwater vehicle that sees
with light: a forward camera with two parallel laser lines (a 2D
rangefinder), a downward camera (visual odometry) and a compass. It
watches and pilots the vehicle over a ZeroMQ link, runs EKF SLAM and
FastSLAM on its streams with parameters tuned while it runs, and records,
replays and reviews mission logs.
.
tankside-cli runs the same core without a display: simulated trials,
Monte-Carlo evaluation, SLAM over recorded logs, log tools and the vehicle
side of the link.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_INSTALL_DIRECTORY tankside)
# Only what the programs need at run time: the test and benchmark programs are not installed.
include(CPack)
