kind: command
executable: ./fake.sh
command: ["{executable}", --seq, "{sequence}", --out, "{output}", --seed, "{seed}", --p, "{param:p}"]
timeout: 20s
memory_limit: 2GiB
min_tracked_fraction: 0.9
parameters:
  - {name: p, type: float, default: 0.2, min: 0, max: 1}
  - {name: mode, type: categorical, default: a, values: [a, b]}
