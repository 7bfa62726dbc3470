# Overlay: the footprint search starts at the nearest ground (the image bottom).
overlay: search_from_nearest
overrides:
  "*/roi.search_start": nearest
