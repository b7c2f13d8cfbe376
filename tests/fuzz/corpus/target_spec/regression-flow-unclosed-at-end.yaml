kind: command
command: ["{executable}"
