pipeline: many
nodes:
  - name: source
    plugin: fake_source
    tick_hz: 0
  - name: gain
    plugin: fake_gain
    params: {gain: 11, mode: cubic}
    inputs: {in: source.outt}
  - name: sink
    plugin: fake_snk
