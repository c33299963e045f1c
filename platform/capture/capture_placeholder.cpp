// Replaced by the capture registry and backends.
