phasespace_add_test(phasespace_animation_tests
  SOURCES
    animate_test.cpp
    changes_test.cpp
    gif_test.cpp
    streamed_frames_test.cpp
    frame_time_test.cpp
    text_layout_test.cpp
    yuv_test.cpp
  LIBRARIES phasespace_animation GTest::gmock)
