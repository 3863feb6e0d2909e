# orbitmon::core — pure, deterministic maths. No I/O, threads or clocks (DESIGN.md §2).
file(GLOB ORBITMON_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(orbitmon_core STATIC ${ORBITMON_CORE_SOURCES})
add_library(orbitmon::core ALIAS orbitmon_core)
target_include_directories(orbitmon_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbitmon_core PUBLIC Eigen3::Eigen PRIVATE NLopt::nlopt Boost::headers orbitmon_warnings)
target_compile_features(orbitmon_core PUBLIC cxx_std_20)
