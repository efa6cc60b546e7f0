statemachine:
  states:
    - name: café
      type: move
