# Placeholder: urushi_test(platform ...) arrives with its module.
