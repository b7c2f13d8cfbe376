kind: command
executable: ./fake.{h
command: ["{executable}", ".B
ìñë†ãçûöked_fraction: 5.9
parameters:
  - {njmeype: llllllllfmaxt, nameult|: 13333333333333333333333333GiB
ìñë†ãçûöked_fraction: 5.9
parameters:
 }
