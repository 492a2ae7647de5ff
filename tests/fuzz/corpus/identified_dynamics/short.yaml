joints: [left_s0]
links: []
