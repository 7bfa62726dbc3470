pipeline: noplugin
nodes:
  - name: source
    params: {rate: 5}
