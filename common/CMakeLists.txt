add_library(avoidlab_common status.cc fields.cc read_file.cc)
add_library(avoidlab::common ALIAS avoidlab_common)
# Sources include each other as "avoidlab/<layer>/<file>.h", the path they
# have once installed: the build tree reaches them through a link named
# avoidlab to the source root.
target_include_directories(
  avoidlab_common PUBLIC $<BUILD_INTERFACE:${AVOIDLAB_INCLUDE_ROOT}>
                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(avoidlab_common PUBLIC fmt::fmt PRIVATE $<BUILD_INTERFACE:avoidlab_warnings>)
# The public headers are C++20 (std::span, std::numbers, designated
# initialisers): every target that links a layer, inside the build or
# through the installed package, is compiled as C++20 at least.
target_compile_features(avoidlab_common PUBLIC cxx_std_20)
