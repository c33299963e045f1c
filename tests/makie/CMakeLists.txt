# Placeholder: urushi_test(makie ...) arrives with core/makie.
