# A node that says why it did not run: the printer runs on its own 10 Hz clock and
# reads the doubler's latest value; before the first value arrives (the ticker starts
# 0.35 s late) it has no input: ticks at 0, 0.1, 0.2 and 0.3 s are did-not-run.
pipeline: cli_reasons
mode: deterministic
seed: 3
duration_s: 1
nodes:
  - name: ticker
    plugin: counter_source
    tick_hz: 10
    tick_offset_ms: 350
    params: {start: 1, step: 1, count: 5}
  - name: doubler
    plugin: gain
    params: {gain: 2}
    inputs:
      in: ticker.out
  - name: printer
    plugin: scalar_printer
    tick_hz: 10
    inputs:
      in: {from: doubler.out, policy: latest}
