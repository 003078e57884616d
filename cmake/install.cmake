# What `cmake --install` (and so the Debian package) puts where. Components: programs, config,
# data, dashboard, systemd, man (man_pages.cmake), msgs (msgs/CMakeLists.txt).
# MYOFEM_INSTALLED_CONFIG_DIR and MYOFEM_INSTALLED_DATA_DIR: the top CMakeLists.txt.

install(TARGETS myofemd myofem-replay myofem-record myofem-export myofem-monitor myofem-command
                myofem-synth myofem-dashboard
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT programs)

# The configs, with the paths into the source tree's data/ pointed at the installed data.
file(GLOB myofem_config_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/*.yaml
     ${PROJECT_SOURCE_DIR}/config/*.xml)
set(myofem_installed_configs)
foreach(source ${myofem_config_sources})
  get_filename_component(name ${source} NAME)
  file(READ ${source} text)
  string(REPLACE "../data/" "${CMAKE_INSTALL_PREFIX}/${MYOFEM_INSTALLED_DATA_DIR}/data/" text
         "${text}")
  file(WRITE ${PROJECT_BINARY_DIR}/etc/myofem/${name} "${text}")
  list(APPEND myofem_installed_configs ${PROJECT_BINARY_DIR}/etc/myofem/${name})
endforeach()
install(FILES ${myofem_installed_configs} DESTINATION ${MYOFEM_INSTALLED_CONFIG_DIR}
        COMPONENT config)

# The bundled recordings and the real biceps, each with its licence.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${MYOFEM_INSTALLED_DATA_DIR}/data
        COMPONENT data)

# The dashboard's page and the parts of its npm packages it loads (each with its licence).
set(web ${PROJECT_SOURCE_DIR}/clients/dashboard/web)
set(web_dest ${MYOFEM_INSTALLED_DATA_DIR}/dashboard/web)
install(FILES ${web}/index.html ${web}/style.css ${web}/main.js ${web}/connection.js
              ${web}/panel.js ${web}/plots.js ${web}/band.js ${web}/mesh_view.js
              ${web}/joint_panel.js ${web}/band_controls.js
        DESTINATION ${web_dest} COMPONENT dashboard)
install(FILES ${web}/node_modules/three/build/three.module.js
              ${web}/node_modules/three/build/three.core.js
        DESTINATION ${web_dest}/node_modules/three/build COMPONENT dashboard)
install(FILES ${web}/node_modules/three/examples/jsm/controls/OrbitControls.js
        DESTINATION ${web_dest}/node_modules/three/examples/jsm/controls COMPONENT dashboard)
install(FILES ${web}/node_modules/three/LICENSE DESTINATION ${web_dest}/node_modules/three
        COMPONENT dashboard)
install(FILES ${web}/node_modules/uplot/dist/uPlot.esm.js ${web}/node_modules/uplot/dist/uPlot.min.css
        DESTINATION ${web_dest}/node_modules/uplot/dist COMPONENT dashboard)
install(FILES ${web}/node_modules/uplot/LICENSE DESTINATION ${web_dest}/node_modules/uplot
        COMPONENT dashboard)

# systemd: the daemon and the dashboard as services of an unprivileged user.
install(FILES ${PROJECT_SOURCE_DIR}/packaging/myofemd.service
              ${PROJECT_SOURCE_DIR}/packaging/myofem-dashboard.service
        DESTINATION lib/systemd/system COMPONENT systemd)
