camera:
  fps: 60
