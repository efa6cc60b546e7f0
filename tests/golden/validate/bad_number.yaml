statemachine:
  name: numbers
  states:
    - {name: go, type: move, movement: free, velocity: .nan}
    - {name: done, type: success}
  transitions:
    - {origin: go, destination: done, events: [{timeout: {duration: 10000000000000000000000000000000000000000000000000000000000000000000000}}]}
