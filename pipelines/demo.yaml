# The smallest pipeline: a 10 Hz counter, doubled, printed. Runs in simulated time.
#   build/bin/mcdt run pipelines/demo.yaml
pipeline: demo
mode: deterministic
seed: 1
duration_s: 2
nodes:
  - name: ticker
    plugin: counter_source
    tick_hz: 10
  - name: doubled
    plugin: gain
    params: {gain: 2.0}
    inputs: {in: ticker.out}
  - name: printer
    plugin: scalar_printer
    inputs: {in: doubled.out}
