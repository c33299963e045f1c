# platform/: what touches devices (window presentation, cameras). Arrives with the kiosk and capture issues.
