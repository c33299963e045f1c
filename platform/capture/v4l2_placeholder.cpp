// Replaced by the V4L2 backend.
