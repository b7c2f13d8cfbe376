# yaml-language-server: $schema=../docs/schema/target.schema.json
# The embedded stereo SLAM as a target of `slamtune run` (docs/usage/run.md):
#   slamtune run --target examples/stvo.yaml --sequence SEQ --frames 0:30 --repeats 2
# Without `executable:` the stvo beside slamtune runs; its parameters are its own listing
# (stvo --print-params), so --set names and values are checked against them before any run.
kind: stvo
timeout: 120s              # wall clock per run: then SIGTERM, and SIGKILL after kill_grace
memory_limit: 4GiB         # address-space limit of each run
min_tracked_fraction: 0.9  # fewer tracked frames: outcome incomplete
