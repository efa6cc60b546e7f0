statemachine:
  states:
    - {name: a, type: move, movement: free, path: [{position: [0, 0, 0]}]}
    - {name: b, type: success}
  transitions:
    - origin: a
      destination: b
      events: [success, {timeout: {duration: 99999}}]
