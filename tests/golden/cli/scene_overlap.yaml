# Two boxes of 5 cm in one spot: they start 50 mm inside each other (MPC705).
objects:
  - {name: a, shape: box, size: [0.05, 0.05, 0.05], position: [0.3, 0.6, 0.025]}
  - {name: b, shape: box, size: [0.05, 0.05, 0.05], position: [0.3, 0.6, 0.025]}
