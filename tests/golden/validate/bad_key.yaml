statemachine:
  name: keys
  ? [a, b]
  : 1
  states:
    - {name: done, type: success}
  transitions: []
