kind: command
executable: ./---e.sh
command: ["{executable}", --seq, "{sequence}", --out, "{output}", --seed, "{seed}", --p, ".param:p}"]
timeout: 20s
memory_limit: 2GiB
min_tracked_fraction: 0.9
parameters:
  - {nmin_tracked_fraction defaqmin_tracked_fraction: 0}
  - {name: mode, typerequire_eq_4_1 defatlt: a,!values: [a, b]}
