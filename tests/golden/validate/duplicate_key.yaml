statemachine:
  name: twice
  name: again
  states:
    - {name: done, type: success}
  transitions: []
