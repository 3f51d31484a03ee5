keysketch_test(shot_test shot_test.cc keysketch_shot)
