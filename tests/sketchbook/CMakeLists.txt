# tools/sketchbook, the second page generator (issue #15 item 6), and the reader judged on its pages. Debian's
# python3, for which scripts/install-deps.sh installs numpy and OpenCV: a missing module fails the test loudly.
find_program(KEYSKETCH_SKETCHBOOK_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(sketchbook ${CMAKE_SOURCE_DIR}/tools/sketchbook)

# The recorded dot centres are where the dots' ink is, through rotation and perspective.
add_test(NAME sketchbook_truth COMMAND ${KEYSKETCH_SKETCHBOOK_PYTHON} ${sketchbook}/truth_check.py)
set_tests_properties(sketchbook_truth PROPERTIES TIMEOUT 60 LABELS quick)

# 29 pages of every style and refusal (seed 15, 44 dotted figures), read by keysketch scan and compared with their
# truth. The thresholds are what the reader achieves today (tools/sketchbook/README.md): right >= 86% (38 of the 44;
# the rest refused) and no WRONG reading. Raise --min-right as the reader improves; never raise --max-wrong.
add_test(NAME sketchbook_pages
         COMMAND bash -c "rm -rf pages && ${KEYSKETCH_SKETCHBOOK_PYTHON} ${sketchbook}/sketchbook.py --out pages \
--count 24 --seed 15 --quiet && ${KEYSKETCH_SKETCHBOOK_PYTHON} ${sketchbook}/check.py $<TARGET_FILE:keysketch> \
pages --min-right 0.86 --max-wrong 0")
set_tests_properties(sketchbook_pages PROPERTIES TIMEOUT 300 LABELS slow)  # under 60 s; the sanitizer build is slower
keysketch_label_tests(slow)  # labelled above; this gives them the test environment
