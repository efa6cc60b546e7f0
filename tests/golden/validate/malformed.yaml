statemachine:
  states:
    - name: a
      type: [move
