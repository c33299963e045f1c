# Placeholder: urushi_test(exhibit ...) arrives with its module.
