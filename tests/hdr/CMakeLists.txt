# Placeholder: urushi_test(hdr ...) arrives with core/hdr.
