# A scene that holds a crate only, for a task that grasps `box` (MPC707, before the run).
surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
objects:
  - {name: crate, shape: box, size: [0.05, 0.05, 0.10], mass: 0.15, position: [0.2, 0.6, 0.05]}
