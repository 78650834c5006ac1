# The dashboard: the page files and the Vega builds they load, copied beside the mcbench binary
# into ${PROJECT_BINARY_DIR}/web/ (what `mcbench serve --web-dir` defaults to). Vega, Vega-Lite
# and vega-embed come from web/node_modules, which scripts/install-deps.sh fills from the
# committed package-lock.json; nothing of them is in the repository.
set(MCB_WEB_NODE_MODULES ${CMAKE_CURRENT_SOURCE_DIR}/node_modules)
set(mcb_web_vendor_sources
  ${MCB_WEB_NODE_MODULES}/vega/build/vega.min.js
  ${MCB_WEB_NODE_MODULES}/vega-lite/build/vega-lite.min.js
  ${MCB_WEB_NODE_MODULES}/vega-embed/build/vega-embed.min.js
)
foreach(f ${mcb_web_vendor_sources})
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "web: ${f} is missing: web/node_modules is not installed or is out of "
                        "date. Run scripts/install-deps.sh (it runs `npm ci` in web/), then "
                        "configure again.")
  endif()
endforeach()

# The pages, by name (ES modules loaded from /static/).
set(mcb_web_pages
  index.html
  style.css
  app.js
  api.js
  nav.js
  json_locate.js
  metric_info.js
  dom.js
  plots.js
  plot_filter.js
  view_jobs.js
  view_submit.js
  view_job.js
  view_trial.js
  view_compare.js
)

set(MCB_WEB_OUT ${PROJECT_BINARY_DIR}/web)
set(mcb_web_outputs)
foreach(f ${mcb_web_pages})
  add_custom_command(OUTPUT ${MCB_WEB_OUT}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different
                             ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${MCB_WEB_OUT}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f}
                     COMMENT "web: ${f}" VERBATIM)
  list(APPEND mcb_web_outputs ${MCB_WEB_OUT}/${f})
endforeach()
foreach(src ${mcb_web_vendor_sources})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${MCB_WEB_OUT}/vendor/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${MCB_WEB_OUT}/vendor/${name}
                     DEPENDS ${src} ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
                     COMMENT "web: vendor/${name}" VERBATIM)
  list(APPEND mcb_web_outputs ${MCB_WEB_OUT}/vendor/${name})
endforeach()
add_custom_target(mcb_web ALL DEPENDS ${mcb_web_outputs})

install(DIRECTORY ${MCB_WEB_OUT} DESTINATION bin COMPONENT runtime)
# Building the binary builds its pages too, so `--target mcbench` gives a working dashboard.
add_dependencies(mcbench mcb_web)

# The metric table for the summary's units, from the binary itself (mcbench metrics --json).
add_custom_command(OUTPUT ${MCB_WEB_OUT}/metrics.json
                   COMMAND ${CMAKE_COMMAND} -DMCBENCH=$<TARGET_FILE:mcbench> -DOUT=${MCB_WEB_OUT}/metrics.json
                           -P ${CMAKE_CURRENT_SOURCE_DIR}/metrics_json.cmake
                   DEPENDS mcbench ${CMAKE_CURRENT_SOURCE_DIR}/metrics_json.cmake
                   COMMENT "web: metrics.json" VERBATIM)
add_custom_target(mcb_web_metrics ALL DEPENDS ${MCB_WEB_OUT}/metrics.json)
