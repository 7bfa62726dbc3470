pipeline: typo
nodse:
  - name: source
    plugin: fake_source
