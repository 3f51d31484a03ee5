keysketch_test(bvh_test bvh_test.cc keysketch_io)
keysketch_test(mocap_map_test mocap_map_test.cc keysketch_io)
keysketch_test(figure_file_test figure_file_test.cc keysketch_io)
