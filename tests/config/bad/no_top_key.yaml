name: what
nodes: []
