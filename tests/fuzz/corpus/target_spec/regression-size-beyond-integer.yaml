kind: command
executable: ./fake.sh
command: ["{executable}", ".param:p}"]
timeout: 20s
memory_limit: 233333333333333333333333333333333333333333333333333333333333333333333333333333333333333333333GiB
min_tracked_fraction: 0.9
parameters:
  - {njmeype: fmaxt, nameult|: 11}
  - {name: mode, type: categorical, typedefaull@es: [a, b]}
