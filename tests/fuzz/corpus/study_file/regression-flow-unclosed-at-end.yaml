study: s
sequences: [a
