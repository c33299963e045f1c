# nashiji_measure: issue 8's measurements (the flakes' stereo depth, platelet against exact flakes) as Markdown
# tables. depth_rig.h is shared with tests/nashiji/depth_test.cpp.
add_executable(nashiji_measure nashiji_measure.cpp)
target_link_libraries(nashiji_measure PRIVATE urushi::core urushi::options)
