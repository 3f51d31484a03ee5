keysketch_test(labeling_test labeling_test.cc)
