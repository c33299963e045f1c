# Placeholder: urushi_test(interaction ...) arrives with its module.
