kind: command
timeout: -3s
memory_limit: 12XB
parameters: [{name: 1}]
