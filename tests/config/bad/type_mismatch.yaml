pipeline: types
nodes:
  - name: blobs
    plugin: fake_blob_source
  - name: sink
    plugin: fake_sink
    inputs:
      in: blobs.out
