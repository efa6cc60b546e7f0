surface:
  size: [1.0]
objects:
  - name: b
    shape: box
