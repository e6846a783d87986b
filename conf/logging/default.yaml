# rerun: 'off' (default, and inside sweeps), 'live' (stream to a viewer at rerun_addr: one already listening there,
# or the venv's .venv/bin/rerun started there) or 'file' (write log.rrd beside log.mcap).
# rerun_addr: host:port the live viewer listens on; 127.0.0.1 keeps it to this machine (0.0.0.0 would open it to the
# network: anyone could send to it or read from it).
defaults:
  - logging_schema
  - _self_
rerun: "off"
rerun_addr: 127.0.0.1:9876
progress: true
chunk_size: 1048576
compression: lz4  # MCAP chunks: lz4 (fast), zstd (~13 % smaller, ~0.6 ms more per table-tennis trial) or none
