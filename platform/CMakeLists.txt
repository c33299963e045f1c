# platform/: what touches devices (window presentation, cameras), each part optional at build time.
add_subdirectory(present)
