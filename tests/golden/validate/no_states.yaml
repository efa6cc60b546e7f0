statemachine:
  name: nothing_to_do
  states: []
  transitions: []
