# environment meshes must be URDFs inside pybullet_data: `mpc validate` refuses what `mpc run` would
statemachine:
  name: mesh_outside
  environment:
    objects:
      - {name: duck, shape: mesh, mesh: duck, size: [0.1], mass: 0.1, position: [0.2, 0.6, 0.0]}
      - {name: secret, shape: mesh, mesh: ../../etc/passwd, size: [0.1], mass: 0.1, position: [0.3, 0.6, 0.0]}
    obstacles:
      - {name: root, shape: mesh, mesh: /etc/shadow, size: [0.1], position: [0.1, 0.6, 0.0]}
  states:
    - {name: approach, type: move, movement: free, object: duck}
    - {name: done, type: success}
  transitions:
    - {origin: approach, destination: done, events: [success]}
