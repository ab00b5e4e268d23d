# The WebAssembly build's dependencies: Debian's header-only packages (Eigen, Boost, nlohmann_json,
# toml++, fmt) as INTERFACE targets named as find_package names them natively. Their folders are
# linked into one include folder of the build's own, so that the host's /usr/include (glibc's
# headers) never comes before emscripten's.
set(MARSATT_HOST_INCLUDE /usr/include CACHE PATH "where the host's header-only packages are")
set(marsatt_web_include ${CMAKE_BINARY_DIR}/host-include)
file(MAKE_DIRECTORY ${marsatt_web_include})
foreach(dir boost nlohmann toml++ fmt)
  if(NOT EXISTS ${MARSATT_HOST_INCLUDE}/${dir})
    message(FATAL_ERROR "marsatt web: ${MARSATT_HOST_INCLUDE}/${dir} is missing (scripts/web installs it)")
  endif()
  file(CREATE_LINK ${MARSATT_HOST_INCLUDE}/${dir} ${marsatt_web_include}/${dir} SYMBOLIC)
endforeach()
add_library(Eigen3::Eigen INTERFACE IMPORTED)
target_include_directories(Eigen3::Eigen SYSTEM INTERFACE ${MARSATT_HOST_INCLUDE}/eigen3)
foreach(t Boost::headers nlohmann_json::nlohmann_json fmt::fmt-header-only)
  add_library(${t} INTERFACE IMPORTED)
  target_include_directories(${t} SYSTEM INTERFACE ${marsatt_web_include})
endforeach()
# fmt's headers; its implementation compiled once, into marsatt (lib/src/fmt.cpp), as natively.
add_library(marsatt_fmt INTERFACE)
target_link_libraries(marsatt_fmt INTERFACE fmt::fmt-header-only)
# One thread: the studies' parallel parts run in turn (lib/studies/parallel.hpp).
add_library(Threads::Threads INTERFACE IMPORTED)
# The erk tables a native build generated (lib/tools/erk_tables.cpp).
set(MARSATT_ERK_TABLES_HEADER "" CACHE FILEPATH "marsatt_erk_tables.hpp from a native build")
if(NOT EXISTS "${MARSATT_ERK_TABLES_HEADER}")
  message(FATAL_ERROR "marsatt web: set MARSATT_ERK_TABLES_HEADER to a native build's generated marsatt_erk_tables.hpp")
endif()
# Exceptions carry the studies' one-line errors to the page: WebAssembly's own (every browser of
# 2022 on), not emscripten's JavaScript emulation, which routes every call that may throw through
# JavaScript and made a validation 2.4x slower than native.
add_compile_options(-fwasm-exceptions -flto)
add_link_options(-fwasm-exceptions -flto)
