statemachine:
  name: structure
  colour: blue
  environment:
    objects:
      - {name: box, shape: box, size: [0.05, 0.05, 0.1], mass: 0.1, position: [0.2, 0.6, 0.05]}
      - {name: box, shape: sphere, size: [0.03], mass: 0.1, position: [0.3, 0.6, 0.03]}
  states:
    - {name: wait, type: move, movement: free}
    - {name: loop, type: move, movement: free, path: [{position: [0.2, 0.6, 0.2]}]}
    - {name: done, type: success}
  transitions:
    - {origin: wait, destination: loop, events: [success]}
    - {origin: loop, destination: wait, events: [success]}
