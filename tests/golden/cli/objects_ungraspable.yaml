# an object set written in centimetres: a 4 m box no trial can grasp
objects:
  - {name: box, shape: box, size: [4, 4, 4], mass: 0.15}
