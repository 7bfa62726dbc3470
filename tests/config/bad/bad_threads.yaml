pipeline: threads
executors:
  - {name: gpu, threads: 0}
nodes:
  - name: source
    plugin: fake_source
