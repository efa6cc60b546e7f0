objects:
  - {name: m, shape: mesh, mesh: nope.urdf, position: [0.2, 0.6, 0.0]}
