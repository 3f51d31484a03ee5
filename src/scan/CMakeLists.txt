# The scan reader links OpenCV privately: no OpenCV type appears in include/keysketch/scan/.
add_library(keysketch_scan image_header.cc rectify.cc binarize.cc printed_lines.cc split.cc bridge.cc joints.cc bones.cc centre_lines.cc template_chains.cc bends.cc dotless.cc debug_picture.cc image_codec.cc read_group.cc scan.cc)
target_include_directories(keysketch_scan PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(keysketch_scan PUBLIC keysketch_core PRIVATE keysketch_label keysketch_read_file keysketch_opencv Boost::boost ${CMAKE_DL_LIBS})
target_compile_definitions(keysketch_scan PRIVATE KEYSKETCH_IMGCODECS_SONAME="${KEYSKETCH_IMGCODECS_SONAME}")
