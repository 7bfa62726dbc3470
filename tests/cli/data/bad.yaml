pipeline: cli_bad
nodes:
  - name: ticker
    plugin: counter_source
    tick_hz: 10
  - name: doubler
    plugin: gian
    inputs:
      in: ticker.out
  - name: printer
    plugin: scalar_printer
    params: {quiet: maybe}
    inputs:
      in: doublr.out
