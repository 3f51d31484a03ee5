# The scan reader links OpenCV privately: no OpenCV type appears in include/keysketch/scan/.
add_library(keysketch_scan image_header.cc rectify.cc binarize.cc printed_lines.cc split.cc bridge.cc joints.cc bones.cc centre_lines.cc template_chains.cc bends.cc dotless.cc debug_picture.cc image_codec.cc png_codec.cc jpeg_codec.cc read_group.cc scan.cc)
target_include_directories(keysketch_scan PUBLIC ${CMAKE_SOURCE_DIR}/include)
# PNG and JPEG, the pages people bring, are read with libpng and libjpeg-turbo: OpenCV's codecs (TIFF, BMP) cost
# 150 libraries to load (image_codec.cc).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
target_link_libraries(keysketch_scan PUBLIC keysketch_core PRIVATE keysketch_label keysketch_read_file keysketch_opencv Boost::boost PNG::PNG JPEG::JPEG ${CMAKE_DL_LIBS})
target_compile_definitions(keysketch_scan PRIVATE KEYSKETCH_IMGCODECS_SONAME="${KEYSKETCH_IMGCODECS_SONAME}")
