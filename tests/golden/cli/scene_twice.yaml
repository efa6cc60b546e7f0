objects:
  - {name: a, shape: sphere, size: [0.02], position: [0.2, 0.6, 0.02]}
obstacles:
  - {name: a, shape: sphere, size: [0.02], position: [0.3, 0.6, 0.02]}
