# Placeholder: urushi_test(capture ...).
