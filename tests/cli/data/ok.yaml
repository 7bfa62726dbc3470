pipeline: cli_ok
mode: deterministic
seed: 3
duration_s: 1
nodes:
  - name: ticker
    plugin: counter_source
    tick_hz: 10
    params: {start: 1, step: 1, count: 5}
  - name: doubler
    plugin: gain
    params: {gain: 2}
    inputs:
      in: ticker.out
  - name: printer
    plugin: scalar_printer
    inputs:
      in: doubler.out
