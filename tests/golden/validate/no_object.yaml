statemachine:
  name: no_object
  states:
    - {name: approach, type: move, movement: free, distance: 0.1}
    - {name: done, type: success}
    - {name: failed, type: failure}
  transitions:
    - {origin: approach, destination: done, events: [success]}
    - {origin: approach, destination: failed, events: [{timeout: {duration: 10}}]}
