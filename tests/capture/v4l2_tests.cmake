# Placeholder: urushi_test(capture_v4l2 ...).
