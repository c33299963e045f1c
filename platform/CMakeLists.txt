# platform/: what touches devices (window presentation, cameras), each part optional at build time.
add_subdirectory(present)
add_subdirectory(capture)
