# The web page's WebAssembly module (scripts/web builds it and the site around it).
add_executable(marsatt_web marsatt_web.cpp)
target_link_libraries(marsatt_web PRIVATE marsatt_studies)
set_target_properties(marsatt_web PROPERTIES OUTPUT_NAME marsatt SUFFIX ".js")
# One ES module factory (createMarsatt) for the browser; the page writes files into its FS.
target_link_options(marsatt_web PRIVATE --bind -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createMarsatt
                    -sENVIRONMENT=web,worker -sDYNAMIC_EXECUTION=0 -sALLOW_MEMORY_GROWTH=1 -sEXPORTED_RUNTIME_METHODS=FS
                    -sFILESYSTEM=1 -sLLD_REPORT_UNDEFINED --no-entry)
