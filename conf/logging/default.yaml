# rerun: 'off' (default, and inside sweeps), 'live' (spawn a viewer) or 'file' (write log.rrd beside log.mcap).
defaults:
  - logging_schema
  - _self_
rerun: "off"
progress: true
chunk_size: 1048576
compression: lz4  # MCAP chunks: lz4 (fast), zstd (~13 % smaller, ~0.6 ms more per table-tennis trial) or none
